//! The `mrbp` command.

fn main() {
    println!("mrbp: being built");
}
