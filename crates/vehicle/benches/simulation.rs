//! The vehicle model's stepping cost on its own: the `mbt` over an ISO 8608 class D road (the
//! terrain crate's generator, seed 1) with a ditch, at 30 km/h and the default 1 ms step, one
//! shot fired. `trackride`'s `default_scenario` bench measures the same through the scenario file,
//! as `trackride run` builds it; this one isolates the library.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use terrain::{Base, Feature, IsoClass, Placement, ProfileBuilder, RandomProfile, Roughness};
use vehicle::{presets, Event, Manoeuvre, Simulation};

const SPEED: f64 = 30.0 / 3.6;
const DURATION: f64 = 60.0;
const DT: f64 = 1e-3;

fn class_d_road_with_a_ditch(gauge: f64) -> terrain::Profile {
    let road = RandomProfile::new(Roughness::Class { class: IsoClass::D }).with_seed(1);
    ProfileBuilder::new(gauge, SPEED * DURATION + 50.0, 0.05)
        .base(Base::Random(road))
        .feature(Feature::Ditch { width: 1.5, depth: 0.4, wall_slope: 2.0 }, Placement::both(300.0))
        .build()
        .expect("valid course")
}

fn bench(c: &mut Criterion) {
    let vehicle = presets::mbt();
    let ground = class_d_road_with_a_ditch(vehicle.track.gauge);
    let events = vec![Event::Fire { at: 20.0, turret_azimuth: 0.0, gun_elevation: 0.035 }];
    let build = || {
        Simulation::new(vehicle.clone(), ground.clone(), Manoeuvre::constant(SPEED), events.clone(), DT)
            .expect("valid scenario")
    };
    let steps = (DURATION / DT).round() as usize;
    let mut group = c.benchmark_group("simulation");
    group.sample_size(10);
    group.bench_function("mbt_iso_d_30kmh_60s_1ms", |b| {
        b.iter_batched(
            build,
            |mut sim| {
                for k in 0..steps {
                    sim.step().expect("step");
                    // a sample every other step: rows at 500 Hz, as the default scenario writes
                    if k % 2 == 1 {
                        std::hint::black_box(sim.sample());
                    }
                }
                sim
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
