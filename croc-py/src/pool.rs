//! The runners and worker threads the module keeps between calls.
//!
//! A runner (workspaces and a cone cache, a few megabytes) is built on a
//! thread with a large stack, since the kernel's workspaces are built by
//! value before they are boxed; a worker thread has a 64 MiB stack. Both
//! are made once and kept, so that a call pays for solving, not for
//! setting up: a one-item `solve_all` costs about one `solve`, and a
//! `solve` from each of several Python threads runs in parallel, each on
//! a runner of its own.
//!
//! After a `fork` (multiprocessing) the child has none of the parent's
//! threads: the pool notices the new process and starts afresh there.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

use croc_cli::batch::WORKER_STACK;
use croc_cli::run::{Outcome, Runner};
use croc_cli::scenario::{Scenario, ScenarioError};

/// What a worker runs, with its own runner.
type Job = Box<dyn FnOnce(&mut Runner) + Send>;

/// The kept state of one process.
struct Pool {
    /// The process it belongs to.
    pid: u32,
    /// Runners free for a solve on the caller's thread.
    free: Vec<Runner>,
    /// The queue of the worker threads, and how many there are.
    jobs: Option<(Sender<Job>, usize)>,
    /// The queue's other end, which every worker shares.
    queue: Arc<Mutex<Receiver<Job>>>,
}

static POOL: Mutex<Option<Pool>> = Mutex::new(None);

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // Nothing holds the lock across a solve: a poisoned one is whole.
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs `f` on this process's pool (made on first use, or afresh in a
/// forked child).
fn with_pool<R>(f: impl FnOnce(&mut Pool) -> R) -> R {
    let mut slot = lock(&POOL);
    let pid = std::process::id();
    if slot.as_ref().is_none_or(|p| p.pid != pid) {
        // A parent's pool in a forked child: its threads are not here.
        // Its queue is forgotten, not dropped (no thread will read it).
        if let Some(old) = slot.take() {
            std::mem::forget(old.jobs);
        }
        let (sender, receiver) = channel();
        drop(sender);
        *slot = Some(Pool {
            pid,
            free: Vec::new(),
            jobs: None,
            queue: Arc::new(Mutex::new(receiver)),
        });
    }
    match slot.as_mut() {
        Some(pool) => f(pool),
        None => unreachable_pool(),
    }
}

#[cold]
fn unreachable_pool() -> ! {
    // `with_pool` fills the slot just above.
    std::process::abort()
}

/// A complete runner, built on a thread with a large stack (its
/// workspaces are boxed: the runner itself moves cheaply).
fn build_runner() -> Result<Runner, String> {
    std::thread::Builder::new()
        .stack_size(WORKER_STACK)
        .spawn(Runner::complete)
        .ok()
        .and_then(|worker| worker.join().ok())
        .ok_or_else(|| "internal error: no thread could build a runner".into())
}

/// Runs `job` on the caller's thread with a runner of the pool's (one
/// built if none is free), given back afterwards.
pub fn with_runner<R>(job: impl FnOnce(&mut Runner) -> R) -> Result<R, String> {
    let mut runner = match with_pool(|p| p.free.pop()) {
        Some(r) => r,
        None => build_runner()?,
    };
    let result = job(&mut runner);
    with_pool(|p| p.free.push(runner));
    Ok(result)
}

/// One batch: its items, the next to take, how many a worker takes at a
/// time, and whether to stop.
struct Batch {
    items: Vec<Arc<Scenario>>,
    next: AtomicUsize,
    chunk: usize,
    cancelled: AtomicBool,
}

/// The answer to item `i` (`None`: its solve panicked).
pub type Answer = (usize, Option<Result<Outcome, ScenarioError>>);

/// A batch under way: answers arrive on `answers` as workers finish them.
pub struct Running {
    batch: Arc<Batch>,
    answers: Receiver<Answer>,
}

/// Starts `items` on `threads` of the pool's workers (started as needed);
/// items are handed out `chunk` consecutive ones at a time (at least one):
/// a sweep's neighbours then run one after another on one runner, each
/// warm-started from the one before, where single items would spread
/// them over the workers. Each answer is sent as soon as it is solved.
pub fn start(items: Vec<Arc<Scenario>>, threads: usize, chunk: usize) -> Result<Running, String> {
    let threads = threads.clamp(1, items.len().max(1));
    let chunk = chunk.max(1);
    let batch = Arc::new(Batch {
        items,
        next: AtomicUsize::new(0),
        chunk,
        cancelled: AtomicBool::new(false),
    });
    let (send, answers) = channel::<Answer>();
    with_pool(|pool| {
        let sender = workers(pool, threads)?;
        for _ in 0..threads {
            let (batch, send) = (Arc::clone(&batch), send.clone());
            let job: Job = Box::new(move |runner: &mut Runner| {
                'batch: while !batch.cancelled.load(Ordering::Relaxed) {
                    let first = batch.next.fetch_add(batch.chunk, Ordering::Relaxed);
                    if first >= batch.items.len() {
                        break;
                    }
                    for i in first..first.saturating_add(batch.chunk) {
                        let Some(item) = batch.items.get(i) else {
                            break 'batch;
                        };
                        if batch.cancelled.load(Ordering::Relaxed) {
                            break 'batch;
                        }
                        let outcome = catch_unwind(AssertUnwindSafe(|| runner.run(item))).ok();
                        if send.send((i, outcome)).is_err() {
                            break 'batch; // the caller gave up on the batch
                        }
                    }
                }
            });
            sender
                .send(job)
                .map_err(|_| "internal error: the workers stopped".to_string())?;
        }
        Ok::<(), String>(())
    })?;
    Ok(Running { batch, answers })
}

/// The pool's queue, with at least `threads` workers on it.
fn workers(pool: &mut Pool, threads: usize) -> Result<Sender<Job>, String> {
    let (sender, mut count) = match pool.jobs.take() {
        Some(jobs) => jobs,
        None => {
            let (sender, receiver) = channel();
            pool.queue = Arc::new(Mutex::new(receiver));
            (sender, 0)
        }
    };
    while count < threads {
        let queue = Arc::clone(&pool.queue);
        let started = std::thread::Builder::new()
            .name("croc-worker".into())
            .stack_size(WORKER_STACK)
            .spawn(move || work(&queue));
        if started.is_err() {
            break;
        }
        count += 1;
    }
    pool.jobs = Some((sender.clone(), count));
    if count == 0 {
        return Err("internal error: no worker thread could start".into());
    }
    Ok(sender)
}

/// A worker: its runner, then job after job until the queue closes.
fn work(queue: &Mutex<Receiver<Job>>) {
    let mut runner = Runner::complete();
    loop {
        // The lock only while waiting for a job, never while running one.
        let job = lock(queue).recv();
        match job {
            Ok(job) => {
                // A panic in a job leaves the worker (and its runner) to
                // the next one: the item's answer is then missing.
                let _ = catch_unwind(AssertUnwindSafe(|| job(&mut runner)));
            }
            Err(_) => return,
        }
    }
}

impl Running {
    /// The answers that came, waiting at most `timeout` for the first and
    /// taking at most `most`; none when none came in that time, `Err` when
    /// no worker is left to send one.
    pub fn wait(&self, timeout: Duration, most: usize) -> Result<Vec<Answer>, ()> {
        let first = match self.answers.recv_timeout(timeout) {
            Ok(answer) => answer,
            Err(RecvTimeoutError::Timeout) => return Ok(Vec::new()),
            Err(RecvTimeoutError::Disconnected) => return Err(()),
        };
        let mut answers = vec![first];
        while answers.len() < most {
            match self.answers.try_recv() {
                Ok(answer) => answers.push(answer),
                Err(_) => break,
            }
        }
        Ok(answers)
    }

    /// The items of the batch.
    pub fn items(&self) -> &[Arc<Scenario>] {
        &self.batch.items
    }

    /// Stops handing out items (those under way finish, unread).
    pub fn cancel(&self) {
        self.batch.cancelled.store(true, Ordering::Relaxed);
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.cancel();
    }
}
