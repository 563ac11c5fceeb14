//! What `--help` tells: each command's own `--time-limit` default (the README's, "Time limits and
//! interrupts") and one example at its end; `swabplan completions SHELL`.

mod support;

use support::swabplan;

/// Every command and its default time limit as the README states it.
const DEFAULTS: [(&str, &str); 20] = [
    ("fk", "600 s"),
    ("cables", "60 s"),
    ("ik", "60 s"),
    ("check", "60 s"),
    ("clearance", "600 s"),
    ("plan", "600 s"),
    ("validate", "600 s"),
    ("bench", "600 s"),
    ("schema", "60 s"),
    ("workspace", "60 s"),
    ("run", "600 s"),
    ("dry-run", "600 s"),
    ("place", "600 s"),
    ("abort", "600 s"),
    ("replan", "600 s"),
    ("sweep", "600 s"),
    ("sweep-merge", "600 s"),
    ("suite", "600 s"),
    ("serve", "none"),
    ("completions", "60 s"),
];

fn stdout(args: &[&str]) -> String {
    let out = swabplan(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The `--time-limit` entry of a help text: its line(s) up to the next option or the end.
fn time_limit_entry(help: &str) -> String {
    let mut lines = help.lines().skip_while(|l| !l.trim_start().starts_with("--time-limit <"));
    let first = lines.next().unwrap_or_default().to_string();
    let rest: Vec<&str> = lines.take_while(|l| !l.trim().is_empty() && !l.trim_start().starts_with('-')).collect();
    std::iter::once(first.as_str()).chain(rest).collect::<Vec<_>>().join(" ")
}

#[test]
fn the_program_lists_exactly_these_commands() {
    let help = stdout(&["--help"]);
    let commands = support::help_commands(&help);
    let expected: Vec<&str> = DEFAULTS.iter().map(|(c, _)| *c).collect();
    assert_eq!(commands, expected, "{help}");
    // The program's own entry names no default: each command's help has its own.
    let entry = time_limit_entry(&help);
    assert!(entry.contains("each command's --help gives its default") && !entry.contains(" s)"), "{entry}");
}

#[test]
fn each_commands_help_gives_its_own_time_limit_default_and_no_other() {
    for (name, default) in DEFAULTS {
        let entry = time_limit_entry(&stdout(&[name, "--help"]));
        assert!(entry.contains(&format!("(default for {name}: {default}")), "{name}: {entry}");
        assert_eq!(entry.matches("default").count(), 1, "{name}: {entry}");
        for (other, _) in DEFAULTS.iter().filter(|(o, _)| *o != name && !name.contains(o)) {
            let named = entry.split(|c: char| !c.is_alphanumeric() && c != '-').any(|w| w == *other);
            assert!(!named, "{name}'s --time-limit help names {other}: {entry}");
        }
        let others = ["600 s", "60 s", "none"].into_iter().filter(|d| *d != default);
        for d in others {
            assert!(!entry.contains(&format!(" {d}")), "{name}: {entry}");
        }
        if name == "serve" {
            assert!(entry.contains("bounds the whole session"), "{entry}");
        }
    }
}

#[test]
fn each_commands_help_ends_with_one_example_of_it() {
    // That each example parses as its command is checked on the parser itself (src/main.rs).
    for (name, _) in DEFAULTS {
        let help = stdout(&[name, "--help"]);
        let last = help.trim_end().lines().last().unwrap_or_default();
        assert!(last.starts_with(&format!("Example: swabplan {name} ")), "{name}: {help}");
        assert_eq!(help.matches("Example:").count(), 1, "{name}: {help}");
    }
}

#[test]
fn completions_for_each_shell_and_bash_names_every_command() {
    let bash = stdout(&["completions", "bash"]);
    // The words offered after `swabplan`: the options, then every command.
    let top = bash
        .lines()
        .map(str::trim)
        .filter_map(|l| l.strip_prefix("opts=\"")?.strip_suffix('"'))
        .find(|o| o.contains("--version"))
        .unwrap_or_else(|| panic!("no top-level word list: {bash}"));
    let words: Vec<&str> = top.split_whitespace().collect();
    for (name, _) in DEFAULTS {
        assert!(words.contains(&name), "bash completion lacks {name}: {top}");
    }
    assert!(bash.contains("complete -F _swabplan"), "{bash}");
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let script = stdout(&["completions", shell]);
        assert!(script.contains("sweep-merge") && script.contains("dry-run"), "{shell}: {script}");
    }
    for bad in [&["completions", "tcsh"][..], &["completions"][..]] {
        let out = swabplan(bad);
        assert_eq!(out.status.code(), Some(2), "{bad:?}");
        assert!(out.stdout.is_empty(), "{bad:?}");
    }
}
