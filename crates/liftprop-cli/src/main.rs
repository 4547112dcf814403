//! The `liftprop` binary (the command line lives in the library,
//! `liftprop_cli`, which the Python package shares for its report).

// A design point allocates about two thousand short-lived buffers; mimalloc's
// thread-local free lists make each allocation cheaper than glibc's and keep
// the sweep's threads from contending for one heap.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    liftprop_cli::main()
}
