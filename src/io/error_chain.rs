//! An error with its causes on one line, `error: cause: cause` (the form the console, the
//! `failure.json` files and a sweep's `runs.csv` give a failure in).

/// `e`, then each of its sources, separated by `": "`.
pub fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cause = c.source();
    }
    s
}
