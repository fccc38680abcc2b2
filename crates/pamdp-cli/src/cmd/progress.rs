//! Progress of an experiment, or of a batch of them: a bar on a terminal (runs done, episodes
//! per second, ETA), plain periodic log lines otherwise (CI, files).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use pamdp_experiment::Progress;

/// Progress on standard error.
pub struct Reporter {
    state: Mutex<State>,
    terminal: bool,
}

struct State {
    bar: Option<ProgressBar>,
    /// The experiments scheduled since the last `end`.
    experiments: usize,
    name: String,
    done: usize,
    pending: usize,
    episodes: u64,
    start: Instant,
    last_line: Instant,
}

/// Log lines at most this often when not on a terminal (and at the end of each experiment).
const LOG_EVERY: Duration = Duration::from_secs(10);

impl Reporter {
    /// A reporter for standard error: a bar if it is a terminal.
    pub fn stderr() -> Self {
        let now = Instant::now();
        Self {
            terminal: std::io::stderr().is_terminal(),
            state: Mutex::new(State {
                bar: None,
                experiments: 0,
                name: String::new(),
                done: 0,
                pending: 0,
                episodes: 0,
                start: now,
                last_line: now,
            }),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl State {
    fn rate(&self) -> f64 {
        self.episodes as f64 / self.start.elapsed().as_secs_f64().max(1e-9)
    }

    fn line(&self) -> String {
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta =
            if self.done == 0 { f64::NAN } else { elapsed / self.done as f64 * (self.pending - self.done) as f64 };
        format!(
            "{}: {}/{} runs, {:.0} episodes/s, {:.0} s elapsed, ETA {:.0} s",
            self.name,
            self.done,
            self.pending,
            self.rate(),
            elapsed,
            eta
        )
    }
}

impl Progress for Reporter {
    fn begin(&self, name: &str, pending: usize, total: usize, episodes: u64) {
        let mut s = self.lock();
        eprintln!("{name}: {pending} of {total} runs to compute, {episodes} training episodes each");
        if s.experiments == 0 {
            let now = Instant::now();
            (s.name, s.done, s.pending, s.episodes, s.start, s.last_line) = (name.to_owned(), 0, 0, 0, now, now);
        }
        s.experiments += 1;
        s.pending += pending;
        if s.experiments > 1 {
            s.name = format!("{} experiments", s.experiments);
        }
        if !self.terminal || s.pending == 0 {
            return;
        }
        let style = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} runs · {msg} · ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        let (length, prefix) = (s.pending as u64, s.name.clone());
        let bar = s.bar.get_or_insert_with(|| ProgressBar::new(0).with_style(style));
        bar.set_length(length);
        bar.set_prefix(prefix);
    }

    fn run_finished(&self, _run: usize, episodes: u64, _seconds: f64) {
        let mut s = self.lock();
        s.done += 1;
        s.episodes += episodes;
        let message = format!("{:.0} episodes/s", s.rate());
        if let Some(bar) = &s.bar {
            bar.set_message(message);
            bar.inc(1);
        } else if s.last_line.elapsed() >= LOG_EVERY {
            s.last_line = Instant::now();
            eprintln!("{}", s.line());
        }
    }

    fn end(&self) {
        let mut s = self.lock();
        s.experiments = 0;
        if let Some(bar) = s.bar.take() {
            bar.finish_and_clear();
        }
        if s.pending > 0 {
            eprintln!("{}", s.line());
        }
    }
}
