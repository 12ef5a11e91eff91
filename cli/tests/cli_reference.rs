//! The CLI reference chapter of the book (`docs/cli.md`) is the `awe`
//! program's own help, generated from its clap argument definitions: `awe
//! --help` and every subcommand's `--help`, found by walking the `Commands:`
//! lists. The test fails when the committed chapter is stale; regenerate it
//! with
//!
//! ```sh
//! AWE_UPDATE_CLI_REFERENCE=1 cargo test --release -p awe-cli --test cli_reference
//! ```

use std::path::PathBuf;
use std::process::Command;

/// The environment variable that makes the test write the chapter.
const UPDATE: &str = "AWE_UPDATE_CLI_REFERENCE";

/// The chapter's path in the repository.
fn chapter() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/cli.md")
}

/// `awe <path...> --help`, which must succeed with help on stdout.
fn help(path: &[String]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_awe"))
        .args(path)
        .arg("--help")
        // clap wraps no help text without its `wrap_help` feature; a
        // terminal's width or colours must not reach the chapter either.
        .env_remove("COLUMNS")
        .env("NO_COLOR", "1")
        .output()
        .expect("run awe");
    assert!(out.status.success(), "awe {} --help failed: {}", path.join(" "), String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("help is UTF-8");
    assert!(!text.contains('\u{1b}'), "awe {} --help printed escape codes", path.join(" "));
    text
}

/// The subcommands a help text lists under `Commands:` (clap's own `help`
/// left out: it prints the same texts).
fn subcommands(help: &str) -> Vec<String> {
    let mut lines = help.lines().skip_while(|l| l.trim_end() != "Commands:").skip(1);
    let mut names = Vec::new();
    for line in lines.by_ref() {
        if !line.starts_with("  ") {
            break;
        }
        // A command's line is "  name  summary"; a wrapped summary's
        // continuation is indented further.
        if line.starts_with("   ") {
            continue;
        }
        let name = line.split_whitespace().next().expect("a command name");
        if name != "help" {
            names.push(name.to_string());
        }
    }
    names
}

/// Appends the section of `awe <path...>` and of every subcommand below it.
fn section(path: &[String], out: &mut String) {
    let text = help(path);
    let title = std::iter::once("awe".to_string()).chain(path.iter().cloned()).collect::<Vec<_>>().join(" ");
    let level = if path.is_empty() { "##" } else { "###" };
    out.push_str(&format!("{level} `{title}`\n\n```text\n{}\n```\n\n", text.trim_end()));
    for name in subcommands(&text) {
        let mut sub = path.to_vec();
        sub.push(name);
        section(&sub, out);
    }
}

/// The whole chapter.
fn render() -> String {
    let mut out = String::from(
        "# CLI reference\n\n\
         The `awe` program's help, generated from its argument definitions (clap):\n\
         `awe --help` and every subcommand's `--help`. Do not edit this page by hand;\n\
         after changing an argument, regenerate it with\n\n\
         ```sh\n\
         AWE_UPDATE_CLI_REFERENCE=1 cargo test --release -p awe-cli --test cli_reference\n\
         ```\n\n\
         (`cli/tests/cli_reference.rs`, which fails when this page is stale). The same\n\
         definitions give a man page (`awe man > awe.1`) and shell completions\n\
         (`awe completions bash`, also `zsh`, `fish`, `elvish`, `powershell`).\n\n\
         The exit status is 0 on success, 1 when a subcommand fails (`error: ...` on\n\
         stderr) and 2 for a usage error (an unknown option, a value that does not\n\
         parse). With `--json` (`study`, `compare`, `scale`) an error is also printed\n\
         on stdout as one JSON line, `{\"error\": {\"kind\": KIND, \"message\": TEXT}}`:\n\
         TEXT is what stderr shows after `error: ` (the first line of a usage error),\n\
         KIND one of ",
    );
    let kinds: Vec<String> = awe_cli::program::ERROR_KINDS.iter().map(|k| format!("`{k}`")).collect();
    out.push_str(&format!(
        "{} or {}.\n\
         The Python package's `awe` command (`pip install awe-altitude`) is this same\n\
         program.\n\n",
        kinds[..kinds.len() - 1].join(", "),
        kinds[kinds.len() - 1]
    ));
    section(&[], &mut out);
    format!("{}\n", out.trim_end())
}

#[test]
fn cli_reference_chapter_is_current() {
    let fresh = render();
    // Every subcommand has its own section (the walk found them all).
    let top = help(&[]);
    let names = subcommands(&top);
    for name in ["study", "run", "synth", "compare", "scale"] {
        assert!(names.iter().any(|n| n == name), "awe --help lists no {name}: {names:?}");
        assert!(fresh.contains(&format!("### `awe {name}`")), "no section for awe {name}");
    }
    let path = chapter();
    if std::env::var_os(UPDATE).is_some() {
        std::fs::write(&path, &fresh).expect("write docs/cli.md");
        return;
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == fresh,
        "docs/cli.md is stale (the awe program's help changed): regenerate it with\n  \
         {UPDATE}=1 cargo test --release -p awe-cli --test cli_reference"
    );
}

#[test]
fn subcommand_lists_are_read_from_clap_help() {
    let help = "Usage: awe <COMMAND>\n\nCommands:\n  study  Run the study\n  run    One run\n         wrapped summary\n  help   Print this message\n\nOptions:\n  -h, --help  Print help\n";
    assert_eq!(subcommands(help), ["study", "run"]);
    assert!(subcommands("Usage: awe synth [OPTIONS]\n\nOptions:\n  -h, --help\n").is_empty());
}
