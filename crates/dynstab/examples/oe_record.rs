#[path = "../tests/it/identify_output_error.rs"]
#[allow(dead_code)]
mod support;
fn main() {
    let (record, _) = support::navion_record(20.0);
    let r = support::noisy(&record, 1.0, 7);
    let names: Vec<&str> = dynstab::identify::CHANNELS
        .iter()
        .copied()
        .chain(["thrust", "altitude"])
        .collect();
    println!("{}", names.join(","));
    for i in 0..r.len() {
        let row: Vec<String> = names
            .iter()
            .map(|n| format!("{:.10e}", r.channel(n).unwrap()[i]))
            .collect();
        println!("{}", row.join(","));
    }
}
