//! The `liftprop` binary (the command line lives in the library,
//! `liftprop_cli`, which the Python package shares for its report).

fn main() -> std::process::ExitCode {
    liftprop_cli::main()
}
