//! The paper's Fig. 5/9 transfer as `transfer` flags, shared by the CLI
//! tests (included with `#[path]`).

/// `--from 0,0,0.25 --to 0.18,0.10,1.0 --amax 10`.
pub const FIG5: [&str; 6] = [
    "--from",
    "0,0,0.25",
    "--to",
    "0.18,0.10,1.0",
    "--amax",
    "10",
];
