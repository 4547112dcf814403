//! # liftprop
//!
//! Rapid estimation of the steady and dynamic (1xP–nxP) blade loads of lifting
//! propellers in forward flight, after the frequency-domain procedure of
//! *Rapid dynamic load estimation procedure for lifting propellers in forward
//! flight* (equation numbers `(n)` in these docs refer to that paper).
//!
//! Conventions, used everywhere: SI units and radians; blade frame x along the
//! blade (outward), z along the rotor axis in the thrust direction, y = z × x
//! (towards the leading edge); rotation +Ω about +z; azimuth Ψ = 0 with the blade
//! pointing downstream, advancing side at Ψ = 90°.
//!
//! The library does no printing and no I/O in its physics: plain data in,
//! plain data out. The `liftprop` command line is a thin layer over it.

pub mod aero;
pub mod airfoil;
pub mod analyses;
pub mod attribution;
pub mod banded;
pub mod beam;
pub mod case;
pub mod fatigue;

pub mod harmonic;
pub mod inflow;
pub mod interp;
pub mod legacy;
pub mod linearisation;
pub mod loads;
pub mod modal;
pub mod pipeline;
pub mod resonance;
pub mod schema;
pub mod small_eigen;
pub mod stability;
pub mod steady;
pub mod stress;
pub mod survey;
pub mod sweep;
pub mod transient;
pub mod typical_section;
pub mod unsteady;
