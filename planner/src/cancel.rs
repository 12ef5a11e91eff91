//! Cooperative cancellation of the long computations (season, study,
//! comparison, scaling run).
//!
//! A caller that may want to stop a computation early (the Python package on
//! Ctrl-C) makes a [`Token`], runs the computation inside [`scope`], and
//! calls [`Token::cancel`] from another thread. The loops check [`check`]
//! once per planning epoch, so the computation returns
//! [`Cancelled`] within one epoch of the request, through its own typed
//! error (`SolveError::Cancelled`, and so `RunError::Solve`).
//!
//! The token is scoped to the current thread rather than passed through
//! every signature: the season simulator is reached from the study, the
//! comparison and single runs alike, and none of them needs to know whether
//! anyone is listening. A computation that spawns threads passes the token
//! on with [`current`] and [`scope`]. Outside any scope nothing is ever
//! cancelled and [`check`] costs one thread-local read.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use thiserror::Error;

/// The computation was cancelled through its [`Token`] before it finished.
#[derive(Debug, Error, Clone, Copy, PartialEq, Eq)]
#[error("cancelled before it finished")]
pub struct Cancelled;

/// A cancellation request shared between the computation and the thread
/// that may cancel it (cheap to clone: all clones share one flag).
#[derive(Debug, Clone, Default)]
pub struct Token(Arc<AtomicBool>);

impl Token {
    /// A token not (yet) cancelled.
    pub fn new() -> Token {
        Token::default()
    }

    /// Asks every computation running in a [`scope`] of this token to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`Token::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Token>> = const { RefCell::new(None) };
}

/// Runs `f` with `token` as this thread's cancellation token (restoring the
/// previous one afterwards, also when `f` unwinds).
pub fn scope<T>(token: Token, f: impl FnOnce() -> T) -> T {
    struct Restore(Option<Token>);
    impl Drop for Restore {
        fn drop(&mut self) {
            CURRENT.with(|c| *c.borrow_mut() = self.0.take());
        }
    }
    let _restore = Restore(CURRENT.with(|c| c.borrow_mut().replace(token)));
    f()
}

/// This thread's token, to pass on to threads a computation spawns.
pub fn current() -> Option<Token> {
    CURRENT.with(|c| c.borrow().clone())
}

/// `Err(Cancelled)` once this thread's token is cancelled; `Ok` outside any scope.
pub fn check() -> Result<(), Cancelled> {
    match CURRENT.with(|c| c.borrow().as_ref().is_some_and(Token::is_cancelled)) {
        true => Err(Cancelled),
        false => Ok(()),
    }
}

/// Runs `f` in `token`'s scope when there is one, else as is (for threads
/// spawned by a computation: `within(current(), ...)`).
pub fn within<T>(token: Option<Token>, f: impl FnOnce() -> T) -> T {
    match token {
        Some(t) => scope(t, f),
        None => f(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_follows_the_scoped_token_and_restores_the_outer_one() {
        assert_eq!(check(), Ok(()));
        let outer = Token::new();
        scope(outer.clone(), || {
            assert_eq!(check(), Ok(()));
            let inner = Token::new();
            inner.cancel();
            scope(inner, || assert_eq!(check(), Err(Cancelled)));
            assert_eq!(check(), Ok(()), "the inner scope's token is gone");
            outer.cancel();
            assert_eq!(check(), Err(Cancelled));
        });
        assert_eq!(check(), Ok(()), "outside any scope nothing is cancelled");
    }

    #[test]
    fn spawned_threads_see_the_token_passed_on() {
        let token = Token::new();
        token.cancel();
        scope(token, || {
            let passed = current();
            let seen = std::thread::scope(|s| s.spawn(move || within(passed, check)).join().unwrap());
            assert_eq!(seen, Err(Cancelled));
            let not_passed = std::thread::scope(|s| s.spawn(check).join().unwrap());
            assert_eq!(not_passed, Ok(()), "a thread-local token is not inherited");
        });
    }
}
