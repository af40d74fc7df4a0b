//! Prints the generic hand as RON: the starting point for a custom `.hand.ron` model.
//!
//! ```sh
//! cargo run --example export_model > assets/hands/generic.hand.ron
//! ```

use bevy_hand::anatomy::HandModel;

fn main() {
    println!("{}", HandModel::generic().to_ron());
}
