//! Runs the sympy derivation with its pinned sympy, provisioning a private
//! virtual environment under the workspace's `target/` the first time.
//!
//! This is what lets `cargo test` and `croc-codegen regenerate` work on a
//! fresh machine with nothing installed by hand but Python itself. Other
//! pinned Python scripts (such as the exact cone fixture of `tests/`) get
//! an environment of their own the same way, with [`venv_for`].

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The checkout the derivation runs in (the directory holding
/// `derivation/variants.toml`), found at run time: `CROC_ROOT` when set,
/// else the nearest such directory from the current one upwards (cargo
/// runs tests in their package's directory, commands run from a
/// checkout), else the current directory. Found, not compiled in: no
/// checkout path is baked into a binary.
pub fn workspace_root() -> PathBuf {
    if let Some(root) = std::env::var_os("CROC_ROOT") {
        return PathBuf::from(root);
    }
    let here = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    here.ancestors()
        .find(|dir| dir.join("derivation").join("variants.toml").is_file())
        .map_or(here.clone(), Path::to_path_buf)
}

/// `derivation/` in the workspace.
pub fn derivation_dir() -> PathBuf {
    workspace_root().join("derivation")
}

/// The committed derivation output the proc-macro expands (in the
/// kernel's crate, so that it is packaged with it).
pub fn curves_path() -> PathBuf {
    workspace_root().join("croc-kernel").join("curves.json")
}

/// Why a pinned Python environment could not be provisioned.
#[derive(Debug)]
pub enum ProvisionError {
    /// No Python interpreter.
    PythonMissing {
        /// The command tried.
        tried: String,
        /// What running it said.
        detail: String,
    },
    /// `python -m venv` or `pip install` failed.
    Setup {
        /// The command that failed.
        step: String,
        /// Its output.
        output: String,
    },
    /// Reading or writing the environment failed.
    Io(std::io::Error),
}

impl fmt::Display for ProvisionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProvisionError::PythonMissing { tried, detail } => write!(
                f,
                "cannot run `{tried}` ({detail}). CROC's Python scripts (the derivation, the \
                 cone fixture) need Python 3.11 or newer with the venv module: install it (Debian/Ubuntu: `apt-get install python3 python3-venv`) \
                 or point CROC_PYTHON at an interpreter"
            ),
            ProvisionError::Setup { step, output } => {
                write!(f, "provisioning a Python environment failed at `{step}`:\n{output}")
            }
            ProvisionError::Io(e) => write!(f, "provisioning a Python environment: {e}"),
        }
    }
}

impl std::error::Error for ProvisionError {}

impl From<std::io::Error> for ProvisionError {
    fn from(e: std::io::Error) -> Self {
        ProvisionError::Io(e)
    }
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

fn run(step: &str, cmd: &mut Command) -> Result<(), ProvisionError> {
    let out = cmd.stdin(Stdio::null()).output()?;
    if out.status.success() {
        Ok(())
    } else {
        Err(ProvisionError::Setup {
            step: step.to_string(),
            output: format!(
                "{}{}",
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            ),
        })
    }
}

/// Fails with what to install when `base` cannot be run.
fn check_interpreter(base: &str) -> Result<(), ProvisionError> {
    let missing = |detail: String| ProvisionError::PythonMissing {
        tried: base.to_string(),
        detail,
    };
    match Command::new(base)
        .arg("--version")
        .stdin(Stdio::null())
        .output()
    {
        Ok(out) if out.status.success() => Ok(()),
        Ok(out) => Err(missing(
            String::from_utf8_lossy(&out.stderr).trim().to_string(),
        )),
        Err(e) => Err(missing(e.to_string())),
    }
}

/// The interpreter of a virtual environment holding exactly the pinned
/// requirements of the derivation, created (once per requirements change)
/// under `target/`.
pub fn provision() -> Result<PathBuf, ProvisionError> {
    venv_for(
        &derivation_dir().join("requirements.txt"),
        "derivation-venv",
    )
}

/// The interpreter of a virtual environment `target/NAME` holding exactly
/// the requirements file `requirements_path`, created the first time and
/// again whenever that file changes. `name` must be unique to the file.
pub fn venv_for(requirements_path: &Path, name: &str) -> Result<PathBuf, ProvisionError> {
    let requirements = std::fs::read_to_string(requirements_path)?;
    let venv = target_dir().join(name);
    let python = venv.join("bin").join("python");
    let stamp = venv.join("croc-requirements.txt");
    if python.exists() && std::fs::read_to_string(&stamp).ok().as_deref() == Some(&requirements) {
        return Ok(python);
    }

    let base = std::env::var("CROC_PYTHON").unwrap_or_else(|_| "python3".to_string());
    check_interpreter(&base)?;

    // Build beside the final place and rename, so an interrupted or
    // concurrent setup never leaves a half-made environment in use.
    std::fs::create_dir_all(target_dir())?;
    let staging = target_dir().join(format!("{name}.tmp-{}", std::process::id()));
    if staging.exists() {
        std::fs::remove_dir_all(&staging)?;
    }
    run(
        &format!("{base} -m venv"),
        Command::new(&base).arg("-m").arg("venv").arg(&staging),
    )?;
    let staged_python = staging.join("bin").join("python");
    run(
        &format!("pip install -r {}", requirements_path.display()),
        Command::new(&staged_python)
            .args([
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "-r",
            ])
            .arg(requirements_path),
    )?;
    std::fs::write(staging.join("croc-requirements.txt"), &requirements)?;
    if venv.exists() {
        std::fs::remove_dir_all(&venv)?;
    }
    if let Err(e) = std::fs::rename(&staging, &venv) {
        // Another process finished first: use its environment.
        std::fs::remove_dir_all(&staging).ok();
        if !python.exists() {
            return Err(e.into());
        }
    }
    Ok(python)
}

/// A command running `derivation/derivate.py ARGS` with the pinned sympy.
pub fn derivation_command(args: &[&str]) -> Result<Command, ProvisionError> {
    let python = provision()?;
    let mut cmd = Command::new(python);
    cmd.arg(derivation_dir().join("derivate.py"))
        .args(args)
        .current_dir(workspace_root())
        .stdin(Stdio::null());
    Ok(cmd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_interpreter_says_what_to_install() {
        let e = check_interpreter("croc-no-such-python3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("cannot run `croc-no-such-python3`"), "{e}");
        assert!(e.contains("apt-get install python3 python3-venv"), "{e}");
    }
}
