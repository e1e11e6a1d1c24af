//! Old flag spellings, kept for one release (docs/conventions.md, "One spelling per
//! quantity"): each is rewritten to its new spelling before the command line is parsed, with a
//! deprecation note on standard error, so the old and the new spelling give the same output.

/// How an old spelling maps to the new one.
#[derive(Clone, Copy)]
enum Rewrite {
    /// `--old VALUE` → `--new VALUE`.
    Rename(&'static str),
    /// `--mass VALUE` where VALUE is a number (kilograms, the old meaning) → `--mass-kg VALUE`;
    /// a path stays `--mass FILE.mass`.
    MassNumber,
}

/// (commands the spelling applies to, old flag, rewrite). `*` is every command.
const OLD_SPELLINGS: &[(&[&str], &str, Rewrite)] = &[
    (&["*"], "--airspeed", Rewrite::Rename("--speed")),
    (&["*"], "--rho", Rewrite::Rename("--density")),
    (&["derivatives"], "--mass-file", Rewrite::Rename("--mass")),
    (&["derivatives", "vspaero"], "--mass", Rewrite::MassNumber),
    (
        &["oscillate", "forced"],
        "--alpha0",
        Rewrite::Rename("--alpha"),
    ),
];

/// The command line with every old spelling replaced by its new one, and the deprecation notes
/// to print (one per old spelling used).
pub fn rewrite(args: Vec<String>) -> (Vec<String>, Vec<String>) {
    // The (sub)command words before the first flag name which spellings apply.
    let words: Vec<&str> = args
        .iter()
        .skip(1)
        .take_while(|a| !a.starts_with('-'))
        .map(String::as_str)
        .collect();
    let applies = |commands: &[&str]| {
        commands
            .iter()
            .any(|c| *c == "*" || words.first() == Some(c) || words.get(1) == Some(c))
    };
    let mut out = Vec::with_capacity(args.len());
    let mut notes: Vec<String> = Vec::new();
    let mut i = 0;
    while i < args.len() {
        let arg = &args[i];
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (arg.as_str(), None),
        };
        let rule = OLD_SPELLINGS
            .iter()
            .find(|(commands, old, _)| *old == flag && applies(commands));
        let Some((_, old, rewrite)) = rule else {
            out.push(arg.clone());
            i += 1;
            continue;
        };
        let value = inline.clone().or_else(|| args.get(i + 1).cloned());
        let new = match rewrite {
            Rewrite::Rename(new) => Some(*new),
            Rewrite::MassNumber => value
                .as_deref()
                .filter(|v| v.trim().parse::<f64>().is_ok() && !std::path::Path::new(v).exists())
                .map(|_| "--mass-kg"),
        };
        match new {
            Some(new) => {
                let note = format!(
                    "{old} is deprecated and will be removed in the next release: use {new}{}",
                    if matches!(rewrite, Rewrite::MassNumber) {
                        " for a mass in kilograms (--mass now names a FILE.mass)"
                    } else {
                        ""
                    }
                );
                if !notes.contains(&note) {
                    notes.push(note);
                }
                match inline {
                    Some(v) => out.push(format!("{new}={v}")),
                    None => out.push(new.to_string()),
                }
            }
            None => out.push(arg.clone()),
        }
        i += 1;
    }
    (out, notes)
}

#[cfg(test)]
mod tests {
    use super::rewrite;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(str::to_string).collect()
    }

    #[test]
    fn old_spellings_become_new_ones_with_a_note() {
        let (args, notes) = rewrite(words("dynstab modes uav.avl --mass uav.mass --airspeed 20"));
        assert_eq!(
            args,
            words("dynstab modes uav.avl --mass uav.mass --speed 20")
        );
        assert_eq!(notes.len(), 1);
        assert!(notes[0].contains("--airspeed is deprecated"), "{notes:?}");
        let (args, _) = rewrite(words("dynstab modes x --rho=1.1"));
        assert_eq!(args, words("dynstab modes x --density=1.1"));
    }

    #[test]
    fn a_number_after_mass_is_kilograms_only_where_it_used_to_be() {
        let (args, notes) = rewrite(words("dynstab derivatives uav --mass 12 --speed 25"));
        assert_eq!(
            args,
            words("dynstab derivatives uav --mass-kg 12 --speed 25")
        );
        assert_eq!(notes.len(), 1);
        let (args, notes) = rewrite(words("dynstab derivatives uav --mass uav.mass"));
        assert_eq!(args, words("dynstab derivatives uav --mass uav.mass"));
        assert!(notes.is_empty());
        let (args, _) = rewrite(words("dynstab import vspaero m.stab --mass 1.2"));
        assert_eq!(args, words("dynstab import vspaero m.stab --mass-kg 1.2"));
        // `modes --mass` always named a file.
        let (args, notes) = rewrite(words("dynstab modes uav --mass 12"));
        assert_eq!(args, words("dynstab modes uav --mass 12"));
        assert!(notes.is_empty());
    }

    #[test]
    fn spellings_are_rewritten_only_for_their_commands() {
        let (args, notes) = rewrite(words("dynstab fit forced r.csv --alpha0 2"));
        assert_eq!(args, words("dynstab fit forced r.csv --alpha 2"));
        assert_eq!(notes.len(), 1);
        let (args, notes) = rewrite(words("dynstab derivatives uav --alpha0 2"));
        assert_eq!(args, words("dynstab derivatives uav --alpha0 2"));
        assert!(notes.is_empty());
    }
}
