//! An external teacher process: started once with `sh -c CMD`, spoken to in JSON Lines (see
//! [`super::protocol`]). Its stderr is the user's; a reader thread turns its stdout into lines so
//! that a reply can be waited for with a timeout.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::Duration;

/// Why a reply did not come.
#[derive(Debug)]
pub enum Silence {
    /// The process ended (its exit status, when known).
    Exited(Option<ExitStatus>),
    /// No line within the timeout.
    Late(Duration),
}

impl std::fmt::Display for Silence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Silence::Exited(Some(s)) => write!(f, "the teacher exited ({s})"),
            Silence::Exited(None) => write!(f, "the teacher closed its output"),
            Silence::Late(t) => write!(f, "no reply within {:.1} s", t.as_secs_f64()),
        }
    }
}

/// A running external teacher.
pub struct ExecTeacher {
    child: Child,
    stdin: Option<ChildStdin>,
    lines: Receiver<String>,
    timeout: Duration,
}

impl ExecTeacher {
    /// Start `command` under `sh -c`.
    pub fn start(command: &str, timeout: Duration) -> std::io::Result<Self> {
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()?;
        let stdout = child
            .stdout
            .take()
            .ok_or_else(|| std::io::Error::other("no stdout"))?;
        let (tx, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        Ok(ExecTeacher {
            stdin: child.stdin.take(),
            child,
            lines,
            timeout,
        })
    }

    /// Send one line. A teacher that has gone is reported as [`Silence::Exited`].
    pub fn send(&mut self, line: &str) -> Result<(), Silence> {
        let ok = self
            .stdin
            .as_mut()
            .is_some_and(|w| writeln!(w, "{line}").and_then(|_| w.flush()).is_ok());
        if ok {
            Ok(())
        } else {
            Err(Silence::Exited(self.exit_status()))
        }
    }

    /// Send one line and wait for the reply line.
    pub fn ask(&mut self, line: &str) -> Result<String, Silence> {
        self.send(line)?;
        match self.lines.recv_timeout(self.timeout) {
            Ok(reply) => Ok(reply),
            Err(RecvTimeoutError::Timeout) => Err(Silence::Late(self.timeout)),
            Err(RecvTimeoutError::Disconnected) => Err(Silence::Exited(self.exit_status())),
        }
    }

    /// The exit status, waiting briefly for a process whose output has closed.
    fn exit_status(&mut self) -> Option<ExitStatus> {
        for _ in 0..50 {
            if let Ok(Some(s)) = self.child.try_wait() {
                return Some(s);
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        None
    }

    /// Say `end`, close its stdin and give it a second to exit; then stop it.
    pub fn finish(&mut self, end_line: &str) {
        let _ = self.send(end_line);
        self.stdin = None;
        for _ in 0..100 {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for ExecTeacher {
    fn drop(&mut self) {
        self.stdin = None;
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}
