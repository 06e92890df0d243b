//! Offline behaviour cloning of a script: can a small MLP on the chasers' observations
//! reproduce the script's success? Then DAgger rounds (the clone drives, the script labels).
use candle_core::{DType, Device, Tensor};
use candle_nn::{linear, AdamW, Linear, Module, Optimizer, ParamsAdamW, VarBuilder, VarMap};
use maddpg_e::config::Config;
use maddpg_e::evaluate::evaluate;
use maddpg_e::obs::{obs_dim, observe};
use maddpg_e::rng::Rng;
use maddpg_e::scenario::Scenario;
use maddpg_e::scripted::Policy;

struct Net {
    l: Vec<Linear>,
}
impl Net {
    fn fwd(&self, x: &Tensor) -> Tensor {
        let mut h = x.clone();
        for (k, l) in self.l.iter().enumerate() {
            h = l.forward(&h).unwrap();
            h = if k + 1 < self.l.len() {
                h.relu().unwrap()
            } else {
                h.tanh().unwrap()
            };
        }
        h
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let hidden: usize = std::env::var("H").map(|v| v.parse().unwrap()).unwrap_or(64);
    let steps: usize = std::env::var("STEPS")
        .map(|v| v.parse().unwrap())
        .unwrap_or(20000);
    let eps: usize = std::env::var("EPS")
        .map(|v| v.parse().unwrap())
        .unwrap_or(500);
    let rounds: usize = std::env::var("ROUNDS")
        .map(|v| v.parse().unwrap())
        .unwrap_or(3);
    let mut cfg = Config::preset("browser").unwrap();
    for s in &args {
        cfg = cfg.set(s).unwrap();
    }
    let team = cfg.world.counts();
    let (n, od0) = (team.chasers, obs_dim(team));
    // RANK=1: each chaser's observation gains one float, 1 if it is the chaser nearest the
    // target (the catcher of both scripts), else 0.
    let rank = std::env::var("RANK").is_ok();
    // CATCHD=1: and one more, the catcher's distance to the target (what `gather` and `flank`
    // switch on: the holders come in once it is within 0.3).
    let catchd = std::env::var("CATCHD").is_ok();
    // HOLDIN=1: and one more, 1 if a chaser other than the catcher is within 0.28 of the
    // target (what releases `wait`'s catcher).
    let holdin = std::env::var("HOLDIN").is_ok();
    let od = od0 + rank as usize + catchd as usize + holdin as usize;
    let observe_all = |sc: &Scenario, out: &mut Vec<f32>| {
        let mut raw = vec![0f32; n * od0];
        observe(sc, &mut raw);
        out.clear();
        let t = sc.world.target().pos;
        let d: Vec<f64> = (0..n).map(|i| sc.world.movers[i].pos.distance(t)).collect();
        let nearest = (0..n).min_by(|&a, &b| d[a].total_cmp(&d[b])).unwrap();
        for i in 0..n {
            out.extend_from_slice(&raw[i * od0..(i + 1) * od0]);
            if rank {
                out.push((i == nearest) as u8 as f32);
            }
            if catchd {
                out.push(d[nearest] as f32);
            }
            if holdin {
                out.push((0..n).any(|j| j != nearest && d[j] <= 0.28) as u8 as f32);
            }
        }
    };
    let dev = Device::Cpu;
    let vm = VarMap::new();
    let vb = VarBuilder::from_varmap(&vm, DType::F32, &dev);
    let nets: Vec<Net> = (0..n)
        .map(|i| Net {
            l: vec![
                linear(od, hidden, vb.pp(format!("a{i}l0"))).unwrap(),
                linear(hidden, hidden, vb.pp(format!("a{i}l1"))).unwrap(),
                linear(hidden, 2, vb.pp(format!("a{i}l2"))).unwrap(),
            ],
        })
        .collect();
    let mut opt = AdamW::new(
        vm.all_vars(),
        ParamsAdamW {
            lr: 1e-3,
            weight_decay: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    // POLICY=encircle (the default), nearest or close: the script cloned.
    let script = Policy::parse(&std::env::var("POLICY").unwrap_or("encircle".into())).unwrap();
    let mut data_o: Vec<Vec<f32>> = vec![Vec::new(); n];
    let mut data_a: Vec<Vec<f32>> = vec![Vec::new(); n];
    let mut rng = Rng::new(5);
    let act_clone = |nets: &Vec<Net>, obs: &[f32]| -> Vec<[f64; 2]> {
        (0..n)
            .map(|i| {
                let x = Tensor::from_slice(&obs[i * od..(i + 1) * od], (1, od), &dev).unwrap();
                let y: Vec<f32> = nets[i].fwd(&x).flatten_all().unwrap().to_vec1().unwrap();
                [y[0] as f64, y[1] as f64]
            })
            .collect()
    };
    for round in 0..=rounds {
        // Collect: round 0 the script drives (noise 0.1), later the clone drives (noise 0.1).
        let mut sc = Scenario::new(&cfg);
        let mut obs = vec![0f32; n * od];
        for _ in 0..eps {
            sc.reset(&mut rng);
            loop {
                observe_all(&sc, &mut obs);
                let label = script.actions(&sc);
                for i in 0..n {
                    data_o[i].extend_from_slice(&obs[i * od..(i + 1) * od]);
                    data_a[i].extend(label[i].iter().map(|&v| v as f32));
                }
                let mut a = if round == 0 {
                    label
                } else {
                    act_clone(&nets, &obs)
                };
                for x in a.iter_mut() {
                    for v in x.iter_mut() {
                        *v = (*v + 0.1 * rng.normal()).clamp(-1.0, 1.0);
                    }
                }
                let out = sc.step(&a, None, &mut rng);
                if out.terminated || out.truncated {
                    break;
                }
            }
        }
        let rows = data_a[0].len() / 2;
        // Train.
        let mut last = 0.0;
        for step in 0..steps {
            let mut loss_sum: Option<Tensor> = None;
            for i in 0..n {
                let idx: Vec<u32> = (0..256).map(|_| rng.below(rows) as u32).collect();
                let it = Tensor::from_slice(&idx, 256, &dev).unwrap();
                let o = Tensor::from_slice(&data_o[i], (rows, od), &dev)
                    .unwrap()
                    .index_select(&it, 0)
                    .unwrap();
                let a = Tensor::from_slice(&data_a[i], (rows, 2), &dev)
                    .unwrap()
                    .index_select(&it, 0)
                    .unwrap();
                let l = (nets[i].fwd(&o) - a)
                    .unwrap()
                    .sqr()
                    .unwrap()
                    .mean_all()
                    .unwrap();
                loss_sum = Some(match loss_sum {
                    None => l,
                    Some(s) => (s + l).unwrap(),
                });
            }
            let l = loss_sum.unwrap();
            opt.backward_step(&l).unwrap();
            if step + 1 == steps {
                last = l.to_scalar::<f32>().unwrap() / n as f32;
            }
        }
        // Per component MSE over a sample of rows, split by the label's speed component.
        for i in 0..n {
            let m = rows.min(5000);
            let o = Tensor::from_slice(&data_o[i][..m * od], (m, od), &dev).unwrap();
            let y: Vec<f32> = nets[i].fwd(&o).flatten_all().unwrap().to_vec1().unwrap();
            let a = &data_a[i][..m * 2];
            let mut e = [0f64; 2];
            for r in 0..m {
                for k in 0..2 {
                    e[k] += ((y[r * 2 + k] - a[r * 2 + k]) as f64).powi(2) / m as f64;
                }
            }
            println!("  chaser {i}: mse turn {:.4} speed {:.4}", e[0], e[1]);
        }
        let mut o = Vec::new();
        let ev = evaluate(&cfg, 200, 7, false, |sc, _| {
            observe_all(sc, &mut o);
            Ok(act_clone(&nets, &o))
        })
        .unwrap();
        println!(
            "round {round}: {rows} rows, final mse {last:.4}, clone greedy success {}, team share {:.2}",
            ev.successes as f64 / 200.0,
            ev.team_catches as f64 / ev.successes.max(1) as f64
        );
    }
}
