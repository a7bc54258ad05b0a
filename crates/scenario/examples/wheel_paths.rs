//! Prints, every `EVERY` steps of a scenario's run, the hull's path distance, height and pitch,
//! both tracks' tension and each road wheel's centre (path distance and height) and the belt's
//! lift on it from the ground between the wheels, as CSV:
//!
//!     cargo run --release -p scenario --example wheel_paths -- SCENARIO.toml [EVERY]
//!
//! Columns: `t, s, hull_z, pitch, tension_left, tension_right`, then `wN_s, wN_z, wN_lift` per road wheel,
//! left track front to rear, then right. What `docs/scripts/chrono_m113/belt_over_bump.py` reads.

use std::path::Path;

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or("usage: wheel_paths SCENARIO.toml [EVERY]")?;
    let every: u64 = match args.next() {
        Some(a) => a.parse().map_err(|_| format!("EVERY: '{a}' is not a whole number"))?,
        None => 5,
    };
    let loaded = scenario::Loaded::from_file(Path::new(&path)).map_err(|e| e.to_string())?;
    let steps = loaded.scenario.timing().steps;
    let (mut sim, _) = scenario::model::simulation(&loaded).map_err(|e| e.to_string())?;
    let mut header = String::from("t,s,hull_z,pitch,tension_left,tension_right");
    for i in 1..=sim.wheel_count() {
        header += &format!(",w{i}_s,w{i}_z,w{i}_lift");
    }
    println!("{header}");
    for k in 0..steps {
        sim.step().map_err(|e| e.to_string())?;
        if k % every.max(1) == 0 {
            let s = sim.sample();
            let [left, right] = sim.track_tension();
            let mut line = format!("{},{},{},{},{left},{right}", s.t, s.s, s.hull_z, s.pitch);
            for w in sim.wheels() {
                line += &format!(",{},{},{}", w.path_distance, w.height, w.belt_lift);
            }
            println!("{line}");
        }
    }
    Ok(())
}
