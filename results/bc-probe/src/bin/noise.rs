//! How precise must a scripted team be? Its greedy success (200 episodes, `eval --seed 7`'s
//! starts) with Gaussian noise of spread sigma added to its actions each step, clipped to
//! [-1, 1]: on both action components, or on the speed alone.

use maddpg_e::config::Config;
use maddpg_e::evaluate::evaluate;
use maddpg_e::rng::Rng;
use maddpg_e::scripted::Policy;
fn main() {
    let sets = std::env::args().skip(1).collect::<Vec<_>>();
    let mut cfg = Config::preset("browser").unwrap();
    for s in &sets {
        cfg = cfg.set(s).unwrap();
    }
    let pols = std::env::var("POLICIES").unwrap_or("encircle,nearest".into());
    for pol in pols.split(',').map(|p| Policy::parse(p).unwrap()) {
        for sigma in [0.0, 0.05, 0.1, 0.2, 0.3] {
            for which in [0usize, 1] {
                // 0: both action components, 1: speed only
                let mut rng = Rng::new(99);
                let ev = evaluate(&cfg, 200, 7, false, |sc, _| {
                    let mut a = pol.actions(sc);
                    for x in a.iter_mut() {
                        for (k, v) in x.iter_mut().enumerate() {
                            if which == 0 || k == 1 {
                                *v = (*v + sigma * rng.normal()).clamp(-1.0, 1.0);
                            }
                        }
                    }
                    Ok(a)
                })
                .unwrap();
                println!(
                    "{pol:?} sigma {sigma} {} success {}",
                    if which == 0 { "both" } else { "speed" },
                    ev.successes as f64 / 200.0
                );
                if sigma == 0.0 {
                    break;
                }
            }
        }
    }
}
