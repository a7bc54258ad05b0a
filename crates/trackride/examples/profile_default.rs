use trackride::commands::run::model;
use trackride::commands::run::scenario::Loaded;
fn main() {
    let mut loaded = Loaded::builtin().unwrap();
    let steps: u64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(60000);
    let mode = std::env::args().nth(2).unwrap_or("rows".into());
    loaded.scenario.duration = steps as f64 * loaded.scenario.dt;
    let timing = loaded.scenario.timing();
    let mut ride = model::build(&loaded).unwrap();
    let mut ride2 = model::build(&loaded).unwrap();
    let n = trackride::commands::run::outputs::columns(&ride.wheel_labels()).len();
    let mut row = vec![0.0; n];
    let t = std::time::Instant::now();
    let rows = mode == "rows";
    let pair = mode == "pair";
    for step in 1..=steps {
        ride.step().unwrap();
        if pair {
            ride2.step().unwrap();
        }
        if rows && step % timing.decimation == 0 {
            ride.fill_row(&mut row);
            std::hint::black_box(&row);
        }
    }
    let e = t.elapsed().as_secs_f64();
    ride.fill_row(&mut row);
    eprintln!("{:.3} us/step ({mode}), {}", e / steps as f64 * 1e6, row[3]);
}
