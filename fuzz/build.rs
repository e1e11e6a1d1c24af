//! Prepares the CLI's crate root for the `cli_args` target: `crates/dynstab-cli/src/main.rs`
//! without its inner doc comment (not allowed inside `include!`) and with each `mod NAME;`
//! pointed at its file by absolute path, so the target compiles exactly the CLI's sources.

use std::path::Path;

fn main() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../crates/dynstab-cli/src");
    let src = src.canonicalize().expect("crates/dynstab-cli/src exists");
    let main_rs = src.join("main.rs");
    println!("cargo:rerun-if-changed={}", main_rs.display());
    let text = std::fs::read_to_string(&main_rs).expect("read the CLI's main.rs");
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("//!") {
            continue;
        }
        let module = line
            .strip_prefix("mod ")
            .and_then(|rest| rest.strip_suffix(';'))
            .filter(|name| name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'));
        match module {
            Some(name) => {
                let file = if src.join(name).is_dir() {
                    src.join(name).join("mod.rs")
                } else {
                    src.join(format!("{name}.rs"))
                };
                out.push_str(&format!(
                    "#[path = {:?}]\nmod {name};\n",
                    file.display().to_string()
                ));
            }
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    let dest = Path::new(&std::env::var("OUT_DIR").expect("OUT_DIR")).join("cli_main.rs");
    std::fs::write(dest, out).expect("write cli_main.rs");
}
