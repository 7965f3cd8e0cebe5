//! quad-demo flies generated controllers: the modules of `controller::generated` are what
//! `fuzzy codegen --lang rust` writes today for the shipped FPD rule files, and the paper's
//! 40 s helix with each gives the engine's RMSE (to 1e-9 m).

use fuzzy_dsl::codegen::{generate, Float, Lang, Options};
use quad_demo::controller::generated::{self, Surface};
use quad_demo::controller::Cascade;
use quad_demo::model::Params;
use quad_demo::sim::fly;
use quad_demo::study::{Family, Outcome, Setup};

/// `(module, rule file, reducer override, family flying the same rule file)`.
const MODULES: [(&str, &str, Option<&str>, Family); 3] = [
    ("t1_fpd", "t1_fpd.fz", None, Family::T1Fpd),
    ("it2_fpd_bmm", "it2_fpd.fz", None, Family::It2FpdBmm),
    ("it2_fpd_km", "it2_fpd.fz", Some("km"), Family::It2FpdKm),
];

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The committed modules are the generator's output for the shipped files; with
/// `QUAD_DEMO_REGENERATE=1` they are rewritten instead (review the diff).
#[test]
fn generated_modules_are_current() {
    let rewrite = std::env::var_os("QUAD_DEMO_REGENERATE").is_some();
    for (module, file, reducer, _) in MODULES {
        let path = root().join("controllers").join(file);
        let system = fuzzy_dsl::formats::load_path(&path, &[])
            .expect("shipped controller")
            .system;
        let mut options = Options::new(
            Lang::Rust,
            Float::F64,
            format!("quad-demo/controllers/{file}"),
        );
        options.name = Some(module.to_string());
        options.reducer = reducer.map(|r| match r {
            "km" => fuzzy_core::TypeReducer::KarnikMendel,
            other => panic!("reducer {other}"),
        });
        let code = generate(&system, &options).expect("the FPD controllers generate");
        let target = root()
            .join("src/controller/generated")
            .join(format!("{module}.rs"));
        let text = &code.files[0].1;
        if rewrite {
            std::fs::write(&target, text).expect("write the module");
        } else {
            let committed = std::fs::read_to_string(&target).expect("committed module");
            assert!(
                committed == *text,
                "{}: not what `fuzzy codegen` writes today; rerun with QUAD_DEMO_REGENERATE=1",
                target.display()
            );
        }
    }
}

/// The paper's scenario (tuned gains, unlimited rotors, 40 s helix) flown by the engine's
/// controller and by the generated one: the same RMSE to 1e-9 m.
#[test]
fn generated_controllers_fly_the_helix_like_the_engine() {
    let setup = Setup::shipped().unwrap();
    let surfaces: [Surface; 3] = [
        generated::t1_fpd_surface,
        generated::it2_fpd_bmm_surface,
        generated::it2_fpd_km_surface,
    ];
    for ((module, _, _, family), surface) in MODULES.into_iter().zip(surfaces) {
        let plant = Params::default();
        let engine = Outcome::of(
            &setup
                .fly_with(family, &setup.tuned, &plant, &setup.sim)
                .unwrap(),
        );
        let gains = setup.tuned.fuzzy(family).expect("a fuzzy family");
        let axes = generated::axes(surface, gains, &setup.base.pid, setup.sim.dt).unwrap();
        let mut cascade = Cascade::new(axes, setup.base.cascade, &Params::default());
        let helix = setup.helix;
        let flight = fly(&plant, &mut cascade, |t| helix.sample(t), &setup.sim);
        let ours = Outcome::of(&flight);
        assert!(
            engine.completed() && ours.completed(),
            "{module}: {engine:?} {ours:?}"
        );
        for axis in 0..3 {
            let (a, b) = (engine.rmse[axis], ours.rmse[axis]);
            assert!(
                (a - b).abs() <= 1e-9,
                "{module} axis {axis}: engine {a}, generated {b}"
            );
        }
        println!(
            "{module}: RMSE engine {:.12} m, generated {:.12} m",
            engine.total(),
            ours.total()
        );
    }
}
