//! An external teacher process: started once with `sh -c CMD` in a process group of its own,
//! spoken to in JSON Lines (see [`super::protocol`]). Its stderr is the user's.
//!
//! Three threads keep the conversation bounded in time and memory, whatever the teacher does:
//! a writer (so a teacher that never reads its input makes a write time out instead of blocking
//! the run), a reader (lines of at most [`MAX_REPLY_BYTES`], at most `QUEUED_LINES` of them
//! waiting: a teacher that writes without end fills the queue and then blocks, it cannot grow
//! drivepref's memory) and a waiter (the teacher's exit is noticed when it happens, even while a
//! process it started still holds its output open).
//!
//! **One reply per request.** A line that is there before a request is sent (an early reply, or a
//! second reply to the previous request) is a protocol error, reported before the request, so no
//! answer is ever taken from it. After `end` the teacher must say nothing.
//!
//! **Process group.** `sh` may fork the command rather than replace itself (dash does), so the
//! whole group is stopped with SIGKILL whenever a run ends: after `end` and a grace second, on an
//! error, when the teacher is dropped, and on SIGINT/SIGTERM through [`stop_all`].

use std::io::{BufRead, BufReader, Read, Write};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::sync::mpsc::{
    Receiver, RecvTimeoutError, SyncSender, TryRecvError, channel, sync_channel,
};
use std::time::{Duration, Instant};

/// The longest reply line read, in bytes, newline excluded; a longer one fails the run at once.
pub const MAX_REPLY_BYTES: usize = 64 * 1024;
/// Reply lines read ahead of the run at most; the teacher's writes then block.
const QUEUED_LINES: usize = 4;
/// How long a teacher has to exit after `end` before its group is stopped.
const END_GRACE: Duration = Duration::from_secs(1);
/// How long the last output of a teacher that has exited is waited for.
const EXIT_GRACE: Duration = Duration::from_millis(200);

/// Why a reply did not come, or could not be used.
#[derive(Debug, Clone, PartialEq)]
pub enum Silence {
    /// The process ended (its exit status, when known).
    Exited(Option<ExitStatus>),
    /// The teacher closed its output but has not exited.
    Closed,
    /// No line within the timeout.
    Late(Duration),
    /// The request could not be written within the timeout: the teacher does not read its input.
    NotReading(Duration),
    /// A line was there before the request was sent (an early reply, or a second reply to the
    /// request before).
    Unasked(String),
    /// A second line right behind the reply.
    Extra(String),
    /// A reply line longer than [`MAX_REPLY_BYTES`].
    TooLong,
    /// A reply line that is not UTF-8.
    NotUtf8,
    /// Reading the teacher's output failed.
    ReadError(String),
}

impl std::fmt::Display for Silence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Silence::Exited(Some(s)) => match (s.code(), s.signal()) {
                (Some(code), _) => write!(f, "the teacher exited with status {code}"),
                (None, Some(sig)) => write!(f, "the teacher was killed by signal {sig}"),
                _ => write!(f, "the teacher exited ({s})"),
            },
            Silence::Exited(None) => write!(f, "the teacher exited"),
            Silence::Closed => write!(f, "the teacher closed its output"),
            Silence::Late(t) => write!(f, "no reply within {:.1} s", t.as_secs_f64()),
            Silence::NotReading(t) => write!(
                f,
                "the teacher did not read its input within {:.1} s",
                t.as_secs_f64()
            ),
            Silence::Unasked(line) => write!(
                f,
                "received {} before the request was sent (one reply per request: an early or a \
                 second reply)",
                super::protocol::quoted(line)
            ),
            Silence::Extra(line) => write!(
                f,
                "received {} right after the reply (one reply per request)",
                super::protocol::quoted(line)
            ),
            Silence::TooLong => write!(f, "a reply line longer than {MAX_REPLY_BYTES} bytes"),
            Silence::NotUtf8 => write!(f, "a reply line that is not UTF-8"),
            Silence::ReadError(e) => write!(f, "cannot read the teacher's output: {e}"),
        }
    }
}

/// What the reader and waiter threads report.
enum Heard {
    Line(String),
    TooLong,
    NotUtf8,
    Closed,
    ReadError(String),
    Exited(ExitStatus),
}

/// The process groups of the external teachers alive now (see [`stop_all`]).
static LIVE_GROUPS: Mutex<Vec<i32>> = Mutex::new(Vec::new());

fn register(pgid: i32) {
    LIVE_GROUPS
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .push(pgid);
}

fn unregister(pgid: i32) {
    LIVE_GROUPS
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .retain(|&g| g != pgid);
}

/// SIGKILL to every process of group `pgid`.
fn kill_group(pgid: i32) {
    // SAFETY: killpg only sends a signal; a group that no longer exists gives ESRCH.
    unsafe {
        libc::killpg(pgid, libc::SIGKILL);
    }
}

/// Set by [`stop_all_interrupted`]: the run was interrupted, so a teacher's death that follows is
/// the interrupt's doing, not the teacher's fault.
static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// [`stop_all`] for a SIGINT or SIGTERM: first marks the run interrupted ([`interrupted`]), so that
/// a thread that then finds its teacher killed reports the interrupt (exit 130), whichever thread
/// ends the process first.
pub fn stop_all_interrupted() {
    INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst);
    stop_all();
}

/// Whether [`stop_all_interrupted`] has run.
pub fn interrupted() -> bool {
    INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst)
}

/// Stop every external teacher's process group now: for a SIGINT or SIGTERM handler, so that a
/// teacher (which is in a group of its own, out of the terminal's reach) never outlives the run.
/// The runs talking to them then fail at their next read or write.
pub fn stop_all() {
    let groups = LIVE_GROUPS
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .clone();
    for g in groups {
        kill_group(g);
    }
}

/// A running external teacher.
pub struct ExecTeacher {
    pgid: i32,
    requests: Option<SyncSender<Vec<u8>>>,
    written: Receiver<std::io::Result<()>>,
    heard: Receiver<Heard>,
    exited: Option<ExitStatus>,
    closed: bool,
    timeout: Duration,
}

impl ExecTeacher {
    /// Start `command` under `sh -c`, as the leader of a new process group.
    pub fn start(command: &str, timeout: Duration) -> std::io::Result<Self> {
        let mut child = Command::new("sh")
            .arg("-c")
            .arg(command)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .process_group(0)
            .spawn()?;
        let pgid = i32::try_from(child.id()).map_err(std::io::Error::other)?;
        register(pgid);
        let (Some(stdin), Some(stdout)) = (child.stdin.take(), child.stdout.take()) else {
            kill_group(pgid);
            let _ = child.wait();
            unregister(pgid);
            return Err(std::io::Error::other("no pipe to the teacher"));
        };
        let (heard_tx, heard) = sync_channel(QUEUED_LINES);
        let exit_tx = heard_tx.clone();
        std::thread::spawn(move || read_lines(stdout, heard_tx));
        std::thread::spawn(move || {
            if let Ok(status) = child.wait() {
                let _ = exit_tx.send(Heard::Exited(status));
            }
        });
        let (requests, to_write) = sync_channel::<Vec<u8>>(1);
        let (written_tx, written) = channel();
        std::thread::spawn(move || write_lines(stdin, to_write, written_tx));
        Ok(ExecTeacher {
            pgid,
            requests: Some(requests),
            written,
            heard,
            exited: None,
            closed: false,
            timeout,
        })
    }

    /// Take in what the threads reported without waiting. A line is an unasked reply.
    fn drain(&mut self) -> Result<(), Silence> {
        loop {
            match self.heard.try_recv() {
                Ok(h) => self.note(h)?,
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return Ok(()),
            }
        }
    }

    /// Record an exit or a closed output; any other report is an error.
    fn note(&mut self, h: Heard) -> Result<(), Silence> {
        match h {
            Heard::Line(l) => Err(Silence::Unasked(l)),
            Heard::TooLong => Err(Silence::TooLong),
            Heard::NotUtf8 => Err(Silence::NotUtf8),
            Heard::ReadError(e) => Err(Silence::ReadError(e)),
            Heard::Closed => {
                self.closed = true;
                Ok(())
            }
            Heard::Exited(s) => {
                self.exited = Some(s);
                Ok(())
            }
        }
    }

    /// Why the teacher cannot answer any more, once it has exited or closed its output.
    fn gone(&self) -> Option<Silence> {
        match (self.exited, self.closed) {
            (Some(s), _) => Some(Silence::Exited(Some(s))),
            (None, true) => Some(Silence::Closed),
            _ => None,
        }
    }

    /// Send one line, after checking that nothing unasked came first. The write times out like
    /// a read.
    pub fn send(&mut self, line: &str) -> Result<(), Silence> {
        self.drain()?;
        if let Some(gone) = self.gone() {
            // Output closed, exit not yet seen: a teacher that exits at once closes its output
            // a moment before its exit status is known; say how it went when that comes.
            return Err(match gone {
                Silence::Closed => self.wait_for_exit(EXIT_GRACE),
                other => other,
            });
        }
        let mut bytes = Vec::with_capacity(line.len() + 1);
        bytes.extend_from_slice(line.as_bytes());
        bytes.push(b'\n');
        let sent = match self.requests.as_ref().map(|r| r.try_send(bytes)) {
            Some(Ok(())) => true,
            Some(Err(std::sync::mpsc::TrySendError::Full(_))) => {
                return Err(Silence::NotReading(self.timeout));
            }
            _ => false,
        };
        let result = if sent {
            match self.written.recv_timeout(self.timeout) {
                Ok(Ok(())) => return Ok(()),
                Ok(Err(_)) | Err(RecvTimeoutError::Disconnected) => None,
                Err(RecvTimeoutError::Timeout) => Some(Silence::NotReading(self.timeout)),
            }
        } else {
            None
        };
        if let Some(late) = result {
            return Err(late);
        }
        // The pipe is closed: the teacher has gone; say how, as soon as its exit is known.
        Err(self.wait_for_exit(EXIT_GRACE))
    }

    /// After a failed write: the exit status if it comes within `grace`.
    fn wait_for_exit(&mut self, grace: Duration) -> Silence {
        let until = Instant::now() + grace;
        while self.exited.is_none() {
            let left = until.saturating_duration_since(Instant::now());
            match self.heard.recv_timeout(left) {
                Ok(Heard::Exited(s)) => self.exited = Some(s),
                Ok(Heard::Closed) => self.closed = true,
                Ok(_) => {}
                Err(_) => break,
            }
        }
        self.gone().unwrap_or(Silence::Exited(None))
    }

    /// Send one line and wait for its one reply line.
    pub fn ask(&mut self, line: &str) -> Result<String, Silence> {
        self.send(line)?;
        let until = Instant::now() + self.timeout;
        // Once the teacher has exited, its last output is waited for only briefly: a process it
        // started may hold the pipe open for ever.
        let mut exit_deadline: Option<Instant> = None;
        loop {
            let deadline = exit_deadline.map_or(until, |d| d.min(until));
            let left = deadline.saturating_duration_since(Instant::now());
            match self.heard.recv_timeout(left) {
                Ok(Heard::Line(reply)) => {
                    // A second line already there is a second reply.
                    self.drain().map_err(|s| match s {
                        Silence::Unasked(line) => Silence::Extra(line),
                        other => other,
                    })?;
                    return Ok(reply);
                }
                Ok(h) => {
                    self.note(h)?;
                    if self.closed {
                        return Err(self.wait_for_exit(EXIT_GRACE));
                    }
                    if self.exited.is_some() && exit_deadline.is_none() {
                        exit_deadline = Some(Instant::now() + EXIT_GRACE);
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    return Err(match self.gone() {
                        Some(gone) => gone,
                        None => Silence::Late(self.timeout),
                    });
                }
                Err(RecvTimeoutError::Disconnected) => {
                    return Err(self.gone().unwrap_or(Silence::Exited(None)));
                }
            }
        }
    }

    /// Say `end`, close the teacher's input and give it a second to exit, then stop its group.
    /// A line it writes after `end` (or left unread before it) is a protocol error.
    pub fn finish(&mut self, end_line: &str) -> Result<(), Silence> {
        let mut result = self.send(end_line).or_else(|s| match s {
            // A teacher that left after its last reply has nothing more to say.
            Silence::Exited(_) | Silence::Closed => Ok(()),
            other => Err(other),
        });
        self.requests = None;
        let until = Instant::now() + END_GRACE;
        while result.is_ok() && !(self.closed && self.exited.is_some()) {
            let left = until.saturating_duration_since(Instant::now());
            match self.heard.recv_timeout(left) {
                Ok(h) => result = self.note(h),
                Err(_) => break,
            }
        }
        self.stop();
        result
    }

    /// Stop the whole process group now.
    fn stop(&mut self) {
        self.requests = None;
        kill_group(self.pgid);
        unregister(self.pgid);
    }
}

impl Drop for ExecTeacher {
    fn drop(&mut self) {
        self.stop();
    }
}

/// The writer thread: each request is written and flushed, and the result sent back.
fn write_lines(
    mut stdin: ChildStdin,
    requests: Receiver<Vec<u8>>,
    written: std::sync::mpsc::Sender<std::io::Result<()>>,
) {
    for bytes in requests {
        let r = stdin.write_all(&bytes).and_then(|_| stdin.flush());
        let failed = r.is_err();
        if written.send(r).is_err() || failed {
            return;
        }
    }
}

/// The reader thread: lines of at most [`MAX_REPLY_BYTES`], checked for UTF-8.
fn read_lines(stdout: ChildStdout, heard: SyncSender<Heard>) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut line = Vec::new();
        // One byte past the limit tells a line that is too long from one that just fits.
        let limit = (MAX_REPLY_BYTES + 2) as u64;
        let r = (&mut reader).take(limit).read_until(b'\n', &mut line);
        let report = match r {
            Err(e) => Heard::ReadError(e.to_string()),
            Ok(0) => Heard::Closed,
            Ok(_) => {
                let ended = line.last() == Some(&b'\n');
                if ended {
                    line.pop();
                    if line.last() == Some(&b'\r') {
                        line.pop();
                    }
                }
                if line.len() > MAX_REPLY_BYTES {
                    Heard::TooLong
                } else if !ended {
                    // The output closed in the middle of a line: that line is not a reply.
                    Heard::Closed
                } else {
                    match String::from_utf8(line) {
                        Ok(l) => Heard::Line(l),
                        Err(_) => Heard::NotUtf8,
                    }
                }
            }
        };
        let last = !matches!(report, Heard::Line(_));
        if heard.send(report).is_err() || last {
            return;
        }
    }
}
