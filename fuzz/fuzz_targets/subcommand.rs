//! One subcommand's argument grammar, parsed as the binary parses it (deprecated spellings
//! rewritten first, negative numbers accepted as values) but with only that subcommand's clap
//! definition built — once per process, then cloned — so an execution costs the parse, not the
//! construction of the whole CLI.

use std::cell::OnceCell;

thread_local! {
    static COMMAND: OnceCell<clap::Command> = const { OnceCell::new() };
}

/// Parses `args` (the words after `dynstab PATH…`) as the arguments of `A`, the subcommand at
/// `path` (e.g. `["fit", "forced"]`): `None` when clap refuses them.
pub fn parse<A: clap::Args + clap::FromArgMatches>(
    path: &[&'static str],
    args: &[String],
) -> Option<A> {
    let words: Vec<String> = std::iter::once("dynstab")
        .chain(path.iter().copied())
        .map(String::from)
        .chain(args.iter().cloned())
        .collect();
    let (words, _notes) = crate::deprecated::rewrite(words);
    // The rewritten words without the program and the parent subcommands: what `A` parses.
    let parents = path.len();
    let own = words.get(parents..)?.to_vec();
    let command = COMMAND.with(|c| {
        c.get_or_init(|| {
            let name = path.last().copied().unwrap_or("dynstab");
            crate::negative_numbers(A::augment_args(clap::Command::new(name)))
        })
        .clone()
    });
    let matches = command.try_get_matches_from(own).ok()?;
    A::from_arg_matches(&matches).ok()
}
