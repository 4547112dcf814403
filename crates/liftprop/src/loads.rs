//! Blade loads in the fixed frame: the loads the rotor's blades put on the
//! hub, from the periodic root loads of one blade.
//!
//! Every blade of an N-bladed rotor runs through the same periodic response,
//! blade k shifted by 2πk/N in azimuth. The root loads of blade k, rotated
//! from its blade frame into the hub frame and summed over the blades, are
//! the hub loads. Rotating-frame harmonics i of the in-plane components
//! reach the hub at i ± 1, those of the axial components at i, and of all
//! those only the multiples of N survive the sum: a two-bladed rotor passes
//! its 1P bending to the hub (as 0P and 2P), a three-bladed one filters it
//! (the paper's section 5.2; Johnson, *Helicopter Theory*, §12).
//!
//! Hub frame (docs/conventions.md): x_H downstream (the blade at Ψ = 0 points
//! there), y_H towards the advancing side (Ψ = 90°), z_H along the rotor axis
//! in the thrust direction. The blade frame of a blade at azimuth Ψ has
//! x_P = (cos Ψ, sin Ψ, 0), y_P = (−sin Ψ, cos Ψ, 0), z_P = z_H.

use num_complex::Complex64;

use crate::inflow::{HarmonicAnalysis, Harmonics};

/// The root loads of one blade as periodic signals over the azimuth:
/// [F_x, F_y, F_z, M_x, M_y, M_z] that the hub exerts on the blade at its
/// root, blade frame (N, N m) — the root row of the internal loads.
pub type RootLoads = [Harmonics; 6];

/// Loads on the hub from all blades, hub frame, as periodic signals over the
/// azimuth Ψ of blade 0: forces [F_x, F_y, F_z] (N) and moments about the
/// rotor centre [M_x, M_y, M_z] (N m).
#[derive(Debug, Clone, PartialEq)]
pub struct HubLoads {
    /// Force components x_H, y_H, z_H, N.
    pub force: [Harmonics; 3],
    /// Moment components about x_H, y_H, z_H, N m.
    pub moment: [Harmonics; 3],
}

/// The hub loads of `blades` blades with the periodic root loads `root` of
/// one blade, whose root (the clamp) sits at `root_position` in its blade
/// frame (m). The result holds the mean and the harmonics 1..=`orders` of
/// the fixed frame, from `points` azimuth samples (more than 2 × orders).
pub fn hub_loads(
    root: &RootLoads,
    root_position: [f64; 3],
    blades: usize,
    orders: usize,
    points: usize,
) -> HubLoads {
    let blades = blades.max(1);
    // A multiple of the blade count, so every blade's azimuth is a sample.
    let points = points.max(2 * orders + 1).div_ceil(blades) * blades;
    let tau = std::f64::consts::TAU;
    let table: Vec<Complex64> = (0..points)
        .map(|k| Complex64::from_polar(1.0, tau * k as f64 / points as f64))
        .collect();
    let sampled: Vec<Vec<f64>> = root.iter().map(|h| h.samples_with(&table)).collect();
    let mut series = vec![[0.0; 6]; points];
    for (n, out) in series.iter_mut().enumerate() {
        for k in 0..blades {
            let at = (n + k * points / blades) % points;
            let l: [f64; 6] = std::array::from_fn(|c| sampled[c][at]);
            // The blade pushes on the hub with the opposite of the hub's
            // reaction on the blade; its moment about the rotor centre adds
            // the lever of the root position.
            let f = [-l[0], -l[1], -l[2]];
            let x = root_position;
            let m = [
                -l[3] + x[1] * f[2] - x[2] * f[1],
                -l[4] + x[2] * f[0] - x[0] * f[2],
                -l[5] + x[0] * f[1] - x[1] * f[0],
            ];
            let e = table[at];
            let (s, c) = (e.im, e.re);
            let to_hub = |v: [f64; 3]| [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
            let (fh, mh) = (to_hub(f), to_hub(m));
            for i in 0..3 {
                out[i] += fh[i];
                out[3 + i] += mh[i];
            }
        }
    }
    let fft = HarmonicAnalysis::new(points);
    let component = |c: usize| {
        let v: Vec<f64> = series.iter().map(|x| x[c]).collect();
        fft.harmonics(&v, orders)
    };
    HubLoads {
        force: [component(0), component(1), component(2)],
        moment: [component(3), component(4), component(5)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn signal(mean: f64, amplitudes: &[Complex64]) -> Harmonics {
        Harmonics {
            mean,
            amplitudes: amplitudes.to_vec(),
        }
    }

    fn zero() -> Harmonics {
        signal(0.0, &[Complex64::new(0.0, 0.0); 3])
    }

    /// A steady flap shear (the hub pulls each blade down with T/N) gives
    /// the thrust T on the hub with no harmonics, for any number of blades.
    #[test]
    fn steady_thrust_sums() {
        for blades in [2, 3, 4] {
            let root = [
                zero(),
                zero(),
                signal(-100.0, &[Complex64::new(0.0, 0.0); 3]),
                zero(),
                zero(),
                zero(),
            ];
            let h = hub_loads(&root, [0.0; 3], blades, 4, 72);
            assert_abs_diff_eq!(h.force[2].mean, 100.0 * blades as f64, epsilon = 1e-9);
            for a in &h.force[2].amplitudes {
                assert_abs_diff_eq!(a.norm(), 0.0, epsilon = 1e-9);
            }
        }
    }

    /// A 1P root flap moment M_y = Re(m̂ e^{jΨ}) in the rotating frame: by
    /// hand, the blade at Ψ puts −M_y y_P = M_y (sin Ψ, −cos Ψ, 0) on the
    /// hub. With m̂ = 1: M_y(Ψ) = cos Ψ, so per blade M_x = cos Ψ sin Ψ =
    /// ½ sin 2Ψ and M_y = −cos² Ψ = −½ − ½ cos 2Ψ. Two blades (Ψ, Ψ + π):
    /// M_x = sin 2Ψ, M_y = −1 − cos 2Ψ — the 1P bending reaches the hub as a
    /// steady tilt and a 2P vibration. Three blades: the 2P parts cancel and
    /// M_y = −3/2 steady only.
    #[test]
    fn one_p_flap_bending_reaches_the_hub_of_two_blades_only() {
        let one = Complex64::new(1.0, 0.0);
        let z = Complex64::new(0.0, 0.0);
        let root = [
            zero(),
            zero(),
            zero(),
            zero(),
            signal(0.0, &[one, z, z]),
            zero(),
        ];
        let two = hub_loads(&root, [0.0; 3], 2, 4, 72);
        assert_abs_diff_eq!(two.moment[1].mean, -1.0, epsilon = 1e-12);
        // sin 2Ψ = Re(−j e^{j2Ψ}), −cos 2Ψ = Re(−1 e^{j2Ψ}).
        assert_abs_diff_eq!(two.moment[0].amplitudes[1].im, -1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(two.moment[1].amplitudes[1].re, -1.0, epsilon = 1e-12);
        assert_abs_diff_eq!(two.moment[0].amplitudes[0].norm(), 0.0, epsilon = 1e-12);
        let three = hub_loads(&root, [0.0; 3], 3, 4, 72);
        assert_abs_diff_eq!(three.moment[1].mean, -1.5, epsilon = 1e-12);
        for c in 0..3 {
            for a in &three.moment[c].amplitudes {
                assert_abs_diff_eq!(a.norm(), 0.0, epsilon = 1e-12);
            }
        }
    }

    /// The lever of the root position: a steady lag shear F_y at a root at
    /// radius 0.1 m gives the shaft torque −N · 0.1 · F_y (the hub's
    /// reaction on the blade points against the drag, so a drag-resisting
    /// blade has F_y > 0 and the rotor needs driving torque).
    #[test]
    fn root_lever_gives_torque() {
        let root = [
            zero(),
            signal(10.0, &[Complex64::new(0.0, 0.0); 3]),
            zero(),
            zero(),
            zero(),
            zero(),
        ];
        let h = hub_loads(&root, [0.1, 0.0, 0.0], 3, 4, 72);
        assert_abs_diff_eq!(h.moment[2].mean, -3.0, epsilon = 1e-12);
        assert_abs_diff_eq!(h.force[0].mean, 0.0, epsilon = 1e-12);
    }
}
