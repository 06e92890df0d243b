//! Learning from demonstrations with a Q-filtered behaviour-cloning term (`train.demo_bc`,
//! Nair et al. 2018): the replay keeps the demonstrations when its ring wraps and samples them
//! apart; where the critic values the demonstrated action below the actor's, the term does
//! nothing (bit for bit); where it values it above, the actors move towards it; a run with
//! demonstrations resumes exactly; and the config names what the term needs. The same for
//! DAgger's labels (`train.dagger`, Ross et al. 2011): every stored step carries the script's
//! action for its state, which is what drove the world in a noiseless demonstration.

mod common;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use candle_core::{Device, Tensor, Var};
use maddpg_e::config::{Config, TrainConfig};
use maddpg_e::maddpg::Maddpg;
use maddpg_e::replay::{Batch, Replay, Transition};
use maddpg_e::rng::Rng;
use maddpg_e::scripted::Policy;
use maddpg_e::trainer::Trainer;
use maddpg_e::world::Team;

/// A joint transition of three chasers whose reward is `tag` (to tell records apart).
fn push_tagged(rb: &mut Replay, tag: f32) {
    let (o, a) = ([0f32; common::OBS], [0f32; 6]);
    rb.push(&Transition {
        obs: &o,
        act: &a,
        rew: &[tag; 3],
        next_obs: &o,
        terminated: false,
    });
}

#[test]
fn the_replay_keeps_protected_records_when_it_wraps() {
    let mut rb = Replay::new(5, Team::default());
    for tag in [1.0, 2.0] {
        push_tagged(&mut rb, tag); // the demonstrations
    }
    rb.protect();
    assert_eq!(rb.kept(), 2);
    for tag in 10..20 {
        push_tagged(&mut rb, tag as f32); // wraps twice over the three free slots
    }
    let (data, next) = rb.raw();
    let rew_at = |k: usize| data[k * rb.record_len() + common::OBS + 6];
    assert_eq!(
        (rew_at(0), rew_at(1)),
        (1.0, 2.0),
        "the demonstrations stay"
    );
    let mut rest: Vec<f32> = (2..5).map(rew_at).collect();
    rest.sort_by(f32::total_cmp);
    assert_eq!(rest, vec![17.0, 18.0, 19.0], "the others are the newest");
    assert!((2..5).contains(&next));
    // A sample from the kept records draws only demonstrations, and says how many rows are.
    let mut rng = Rng::new(3);
    let mut b = rb.sample(4, &mut rng);
    rb.sample_kept(&mut b, 6, &mut rng);
    assert_eq!((b.size, b.demo), (10, 6));
    assert!(b.rew[4 * 3..].iter().all(|&r| r == 1.0 || r == 2.0));
    // A checkpoint's count comes back, and one that cannot be right is refused in words.
    let (data, next) = (data.to_vec(), next);
    let back = Replay::from_raw(Replay::new(5, Team::default()), data.clone(), next).unwrap();
    assert_eq!(back.clone().with_kept(2).unwrap().kept(), 2);
    let err = back.with_kept(next + 1).unwrap_err().to_string();
    assert!(err.contains("kept replay records do not fit"), "{err}");
}

/// Sets chaser i's critic to `Q_i = c * a_i,x` (its own action's first component; a ReLU pair
/// passes it through the hidden layers), the same for its target.
fn linear_critic(m: &Maddpg, c: f32) {
    let (n, hidden, input) = (3, 64, common::OBS + 6);
    let mut l0 = vec![0f32; n * input * hidden];
    let mut l1 = vec![0f32; n * hidden * hidden];
    let mut l2 = vec![0f32; n * hidden];
    for i in 0..n {
        let slot = common::OBS + 2 * i;
        l0[(i * input + slot) * hidden] = 1.0; // h0 = relu(a_x)
        l0[(i * input + slot) * hidden + 1] = -1.0; // h1 = relu(-a_x)
        l1[i * hidden * hidden] = 1.0;
        l1[i * hidden * hidden + hidden + 1] = 1.0;
        l2[i * hidden] = c;
        l2[i * hidden + 1] = -c;
    }
    let t = |v: &[f32], shape: (usize, usize, usize)| {
        Tensor::from_slice(v, shape, &Device::Cpu).unwrap()
    };
    for vm in [&m.critic_vm, &m.target_critic_vm] {
        let data = vm.data().lock().unwrap();
        let set = |name: &str, v: &Tensor| data[name].set(v).unwrap();
        set("critic.l0.weight", &t(&l0, (n, input, hidden)));
        set("critic.l1.weight", &t(&l1, (n, hidden, hidden)));
        set("critic.l2.weight", &t(&l2, (n, hidden, 1)));
        for k in 0..3 {
            let out = if k == 2 { 1 } else { hidden };
            set(
                &format!("critic.l{k}.bias"),
                &t(&vec![0.0; n * out], (n, 1, out)),
            );
        }
    }
}

/// 64 random rows, then 16 demonstration rows whose every chaser took `(ax, ay)`.
fn batch_with_demos(ax: f32, ay: f32) -> Batch {
    let mut b = common::random_batch(80, 11, 3);
    b.demo = 16;
    for r in 64..80 {
        for i in 0..3 {
            b.act[r * 6 + 2 * i] = ax;
            b.act[r * 6 + 2 * i + 1] = ay;
        }
    }
    b
}

/// A learner whose critic is the linear one and barely moves (critic lr 1e-9).
fn learner(demo_bc: f64) -> Maddpg {
    learner_with(demo_bc, true)
}

fn learner_with(demo_bc: f64, demo_q_filter: bool) -> Maddpg {
    learner_full(demo_bc, 0.0, demo_q_filter)
}

fn learner_full(demo_bc: f64, dagger: f64, demo_q_filter: bool) -> Maddpg {
    let cfg = TrainConfig {
        demo_bc,
        dagger,
        demo_q_filter,
        critic_lr: 1e-9,
        ..TrainConfig::default()
    };
    let m = Maddpg::new(&cfg, Team::default(), &mut Rng::new(4)).unwrap();
    linear_critic(&m, 1.0);
    m
}

fn params(m: &Maddpg) -> Vec<Vec<f32>> {
    m.named_vars()
        .into_iter()
        .map(|(_, v): (String, Var)| v.as_tensor().flatten_all().unwrap().to_vec1().unwrap())
        .collect()
}

/// The mean over `b`'s 16 demonstration rows and the 3 chasers of `f(chaser's action)`.
fn on_demos(m: &Maddpg, b: &Batch, f: impl Fn(&[f32]) -> f32) -> f32 {
    let mut sum = 0.0;
    for r in 64..80 {
        let a = m
            .act(&b.obs[r * common::OBS..(r + 1) * common::OBS])
            .unwrap();
        sum += a.chunks_exact(2).map(&f).sum::<f32>();
    }
    sum / 48.0
}

/// 64 random rows, each labelled with `(ax, ay)` for every chaser (`train.dagger`).
fn batch_with_labels(ax: f32, ay: f32) -> Batch {
    let mut b = common::random_batch(64, 11, 3);
    b.label = [ax, ay].repeat(64 * 3);
    b
}

/// The mean over all of `b`'s rows and the 3 chasers of `f(chaser's action)`.
fn on_rows(m: &Maddpg, b: &Batch, f: impl Fn(&[f32]) -> f32) -> f32 {
    let mut sum = 0.0;
    for r in 0..b.size {
        let a = m
            .act(&b.obs[r * common::OBS..(r + 1) * common::OBS])
            .unwrap();
        sum += a.chunks_exact(2).map(&f).sum::<f32>();
    }
    sum / (3 * b.size) as f32
}

/// 200 update rounds on `b` for both learners.
fn train_both(plain: &mut Maddpg, bc: &mut Maddpg, b: &Batch) {
    for _ in 0..200 {
        plain.update_fast(b).unwrap();
        bc.update_fast(b).unwrap();
    }
}

/// Five update rounds on `b` of a plain learner and of `other`: the same losses and, at the
/// end, the same parameters, bit for bit.
fn updates_as_plain(b: &Batch, mut other: Maddpg) {
    let mut plain = learner(0.0);
    for _ in 0..5 {
        let lp = plain.update_fast(b).unwrap();
        let lo = other.update_fast(b).unwrap();
        assert_eq!(lp.actor, lo.actor);
    }
    assert_eq!(params(&plain), params(&other));
}

/// `gap` (a mean distance from what `b` asks the actors to imitate) shrinks to a fifth under
/// 200 rounds of `other`, and stays five times larger under a plain learner's.
fn pulls_towards(b: &Batch, mut other: Maddpg, gap: impl Fn(&Maddpg) -> f32) {
    let mut plain = learner(0.0);
    let before = gap(&other);
    train_both(&mut plain, &mut other, b);
    let (after_plain, after) = (gap(&plain), gap(&other));
    assert!(
        after < 0.2 * before && after < 0.2 * after_plain,
        "mean gap: {before} at the start, {after} with imitation, {after_plain} without"
    );
}

#[test]
fn the_q_filter_drops_demonstrations_the_critic_values_below_the_actor() {
    // Q_i = a_i,x and every demonstration took a_x = -1, below any tanh output: the filter
    // rejects every row, so imitation changes nothing at all.
    updates_as_plain(&batch_with_demos(-1.0, 0.8), learner(10.0));
}

#[test]
fn accepted_demonstrations_pull_the_actors_towards_them() {
    // a_x = +1 is above every tanh output, so every row passes the filter. Q does not depend
    // on a_y, so only imitation moves a_y towards the demonstrations' 0.8.
    let b = batch_with_demos(1.0, 0.8);
    pulls_towards(&b, learner(10.0), |m| {
        on_demos(m, &b, |a| (a[1] - 0.8).abs())
    });
}

#[test]
fn without_the_q_filter_every_demonstration_is_imitated() {
    // The rows the filter rejects above (a_x = -1 against Q_i = a_i,x): without it the actors
    // move towards them, against the critic, while the plain learner climbs Q.
    let b = batch_with_demos(-1.0, 0.8);
    let mean_ax = |m: &Maddpg| on_demos(m, &b, |a| a[0]);
    let (mut plain, mut bc) = (learner(0.0), learner_with(10.0, false));
    let before = mean_ax(&bc);
    train_both(&mut plain, &mut bc, &b);
    let (after_plain, after_bc) = (mean_ax(&plain), mean_ax(&bc));
    assert!(
        after_bc < -0.5 && after_plain > before,
        "mean a_x on the demonstrations: {before} at the start, {after_bc} imitated without \
         the filter, {after_plain} without imitation"
    );
}

#[test]
fn the_q_filter_drops_labels_the_critic_values_below_the_actor() {
    // As for demonstrations: labels a_x = -1 against Q_i = a_i,x are all rejected.
    updates_as_plain(&batch_with_labels(-1.0, 0.8), learner_full(0.0, 10.0, true));
}

#[test]
fn accepted_labels_pull_the_actors_towards_them_on_every_row() {
    // a_x = +1 passes the filter on every row; only the label term moves a_y towards 0.8.
    let b = batch_with_labels(1.0, 0.8);
    let gap = |m: &Maddpg| on_rows(m, &b, |a| (a[1] - 0.8).abs());
    pulls_towards(&b, learner_full(0.0, 10.0, true), gap);
    // Without the filter the rejected labels (a_x = -1) are imitated, against the critic.
    let b = batch_with_labels(-1.0, 0.8);
    let (mut plain, mut dg) = (learner(0.0), learner_full(0.0, 10.0, false));
    train_both(&mut plain, &mut dg, &b);
    let ax = on_rows(&dg, &b, |a| a[0]);
    assert!(ax < -0.5, "mean a_x {ax}: the labels' -1 was not imitated");
}

#[test]
fn a_batch_without_labels_leaves_the_dagger_term_out() {
    // A learner configured with train.dagger but fed rows from a plain buffer updates as one
    // without it, bit for bit (the term needs the rows' labels).
    let b = common::random_batch(64, 11, 3);
    let (mut plain, mut dg) = (learner(0.0), learner_full(0.0, 10.0, false));
    train_both(&mut plain, &mut dg, &b);
    assert_eq!(params(&plain), params(&dg));
}

/// MADDPG on random starts whose first 20 episodes are the encircling script's, imitated.
fn demo_config() -> Config {
    let mut cfg = Config::preset("touch").unwrap();
    cfg.train.algorithm = maddpg_e::config::Algorithm::Maddpg;
    cfg.task.start = maddpg_e::config::Start::Random;
    cfg.train.episodes = 40;
    cfg.train.demo_episodes = 20;
    cfg.train.demo_bc = 1.0;
    cfg.train.learning_starts = 256;
    cfg.train.replay_capacity = 1_500; // wraps: the demonstrations hold 1,000 records or fewer
    cfg.train.seed = 9;
    cfg
}

/// `cfg` run straight through, and cut after 25 episodes, snapshotted and restored: the same
/// episode lengths and replay records from there on. Returns the straight run and its records.
fn resumes_exactly(cfg: Config) -> (Trainer, Vec<Vec<f32>>) {
    let mut straight = Trainer::new(cfg.clone()).unwrap();
    let (steps, records) = common::run_to_end(&mut straight);
    let mut first = Trainer::new(cfg).unwrap();
    for _ in 0..25 {
        first.run_episode().unwrap();
    }
    let mut resumed = Trainer::restore(&first.snapshot().unwrap()).unwrap();
    let (rest, resumed_records) = common::run_to_end(&mut resumed);
    assert_eq!(steps[25..], rest[..]);
    assert_eq!(records, resumed_records);
    (straight, records)
}

#[test]
fn a_run_with_demonstrations_resumes_exactly() {
    let (straight, _) = resumes_exactly(demo_config());
    assert!(straight.snapshot_parts().unwrap().state.replay_kept > 0);
}

#[test]
fn a_run_with_labels_resumes_exactly() {
    let mut cfg = demo_config();
    cfg.train.dagger = 1.0;
    let (_, records) = resumes_exactly(cfg);
    assert_eq!(
        records[0].len(),
        2 * common::OBS + 6 + 3 + 1 + 6,
        "a label per record"
    );
}

#[test]
fn each_stored_step_is_labelled_with_the_scripts_action_for_its_state() {
    // No noise anywhere: the demonstrations' stored actions are the script's, so their labels
    // equal them; in the actors' episodes the label is what the script would do in the state
    // the step starts from (read off the scenario before the step), not what the actors did.
    let mut cfg = demo_config();
    cfg.train.dagger = 1.0;
    (cfg.train.demo_episodes, cfg.train.episodes) = (2, 3);
    (cfg.train.noise_start, cfg.train.noise_end) = (0.0, 0.0);
    cfg.task.evade.noise = 0.0;
    cfg.train.learning_starts = 1_000_000;
    let mut tr = Trainer::new(cfg).unwrap();
    tr.run_episode().unwrap();
    tr.run_episode().unwrap();
    let demo_steps = tr.snapshot_parts().unwrap().state.replay_next;
    // want[k]: the script's actions in the state before step k of the third episode; the
    // first is skipped below, since that episode's reset happens inside the first run(1).
    let mut want = Vec::new();
    while !tr.finished() {
        want.push(Policy::Encircle.actions(tr.scenario()));
        tr.run(1).unwrap();
    }
    let parts = tr.snapshot_parts().unwrap();
    let (data, len) = parts.replay;
    let records: Vec<&[f32]> = data.chunks_exact(len).collect();
    let (act, label) = (common::OBS, len - 6);
    for r in &records[..demo_steps] {
        assert_eq!(
            r[act..act + 6],
            r[label..],
            "a demonstration's label is its action"
        );
    }
    let mut differs = false;
    for (k, (r, w)) in records[demo_steps + 1..].iter().zip(&want[1..]).enumerate() {
        for (i, a) in w.iter().enumerate() {
            for c in 0..2 {
                assert_eq!(
                    r[label + 2 * i + c],
                    a[c] as f32,
                    "step {}: chaser {i}",
                    k + 1
                );
            }
        }
        differs |= r[act..act + 6] != r[label..];
    }
    assert!(
        differs,
        "the actors did what the script would: the test tells nothing"
    );
}

#[test]
fn demo_policy_picks_the_script_that_drives_the_demonstrations() {
    // Without noise (and a target without any) the demonstrations are the script's own
    // actions (passed on as f32, hence the 1e-6): step for step, the trainer's chasers go where `nearest` sends them, not where
    // `encircle` would.
    let mut cfg = demo_config();
    cfg.train.demo_policy = maddpg_e::config::DemoPolicy::Nearest;
    (cfg.train.noise_start, cfg.train.noise_end) = (0.0, 0.0);
    cfg.task.evade.noise = 0.0;
    let mut tr = Trainer::new(cfg).unwrap();
    tr.run(1).unwrap();
    let mut differs = false;
    for _ in 0..20 {
        let mut sc = tr.scenario().clone();
        let mut other = sc.clone();
        let want = Policy::Nearest.actions(&sc);
        sc.step(&want, None, &mut Rng::new(0));
        other.step(&Policy::Encircle.actions(&other), None, &mut Rng::new(0));
        tr.run(1).unwrap();
        if tr.scenario().t == 1 {
            break; // a new episode began: the comparison ends with the old one
        }
        for i in 0..3 {
            let (got, p) = (tr.scenario().world.movers[i].pos, sc.world.movers[i].pos);
            assert!(got.distance(p) < 1e-6, "chaser {i}: {got} against {p}");
            differs |= other.world.movers[i].pos.distance(p) > 1e-3;
        }
    }
    assert!(
        differs,
        "encircle and nearest agree on every step: the test cannot tell them apart"
    );
}

#[test]
fn the_config_names_what_imitation_needs() {
    let mut cfg = demo_config();
    cfg.train.demo_episodes = 0;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.demo_bc = 1 imitates demonstrations"),
        "{err}"
    );
    let mut cfg = demo_config();
    cfg.train.replay_capacity = 900;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.demo_episodes = 20 of up to task.episode_len = 50 steps must fit below train.replay_capacity = 900"),
        "{err}"
    );
    let mut cfg = demo_config();
    cfg.train.dagger = 2.0;
    cfg.train.engine = maddpg_e::config::Engine::Candle;
    cfg.train.demo_bc = 0.0;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.dagger = 2 imitates the script's labels: it needs train.engine = fast"),
        "{err}"
    );
    cfg.train.dagger = -1.0;
    let err = cfg.validate().unwrap_err().to_string();
    assert!(
        err.contains("train.dagger = -1 is outside [0, 1000]"),
        "{err}"
    );
}
