//! Writing the command's answers to standard output: a closed pipe (`croc
//! batch --json DIR | head`) is how the reader says it has seen enough, so
//! the command then ends quietly with the code it had, as `croc solve`
//! does; any other write error is bad output, exit 2.

use std::io::Write;
use std::process::ExitCode;

/// Prints `text` and ends with `code` (see the module documentation).
pub fn print(text: &str, code: ExitCode) -> ExitCode {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => code,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => code,
        Err(e) => {
            eprintln!("croc: writing the output: {e}");
            ExitCode::from(2)
        }
    }
}
