//! The physical world (SPEC 1): dynamics, bodies, counts, MPE's constants.

use serde::{Deserialize, Serialize};

/// Which equations move the bodies (SPEC 1.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Dynamics {
    /// The paper's kinematics, eq. 4: heading, speed, solid obstacles and walls.
    #[default]
    Paper,
    /// MPE2's force model (simple_tag_v3), for parity with PettingZoo.
    Mpe,
}

/// A mover's size and limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Disc radius.
    pub radius: f64,
    /// Top speed (units per second).
    pub max_speed: f64,
    /// Acceleration at full throttle (paper: dv/dt; mpe: force per unit mass).
    pub accel: f64,
    /// Turn rate at full steer, rad/s (paper dynamics only).
    pub turn_rate: f64,
    /// Lowest speed (paper dynamics only): SPEC 1.1 clamps eq. 4's speed to [0, max_speed];
    /// below 0 the mover may drive backwards, down to this.
    #[serde(default)]
    pub min_speed: f64,
}

/// MPE's physical constants (MPE2 `core.World`), used by the `mpe` dynamics only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MpeConfig {
    /// Velocity damping per step; MPE2 `World.damping` = 0.25.
    pub damping: f64,
    /// Stiffness of the soft contact; MPE2 `World.contact_force` = 1e2.
    pub contact_force: f64,
    /// Softness of the contact; MPE2 `World.contact_margin` = 1e-3.
    pub contact_margin: f64,
    /// Mass of every mover; MPE2 `Entity.initial_mass` = 1.
    pub mass: f64,
}

impl Default for MpeConfig {
    fn default() -> Self {
        MpeConfig {
            damping: 0.25,
            contact_force: 1e2,
            contact_margin: 1e-3,
            mass: 1.0,
        }
    }
}

/// The physical world (SPEC 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// Which dynamics; SPEC 1.1 makes the paper's eq. 4 the default.
    pub dynamics: Dynamics,
    /// Time step in seconds; MPE's `World.dt` = 0.1.
    pub dt: f64,
    /// Half the side of the square arena [-h, h]^2; SPEC 1: h = 1.
    pub arena_half: f64,
    /// The chasers; MPE simple_tag's adversaries (0.075, 1.0, 3.0) and SPEC's 5 rad/s.
    pub chaser: BodySpec,
    /// The target; MPE simple_tag's good agent (0.05, 1.3, 4.0) and SPEC's 6 rad/s.
    pub target: BodySpec,
    /// Obstacle radius; MPE simple_tag's landmarks, 0.2.
    pub obstacle_radius: f64,
    /// Number of chasers, 2 to 8 ([`MAX_CHASERS`]); the paper's 3 (Table 3).
    pub chasers: usize,
    /// Number of obstacles, 0 to 8 ([`MAX_OBSTACLES`]); the paper's 2 (Table 3).
    /// Other counts than the paper's 3 and 2 need `task.start = "random"`: Table 3 places
    /// exactly those.
    pub obstacles: usize,
    /// Constants of the `mpe` dynamics.
    pub mpe: MpeConfig,
}

impl WorldConfig {
    /// How many of each body, without the observation's layout (`obs_catcher` is false): for
    /// what the bodies alone size (frames, the target's observation, the start's placing).
    /// Anything sized by a chaser's observation takes [`Config::team`].
    pub fn counts(&self) -> Team {
        Team {
            chasers: self.chasers,
            obstacles: self.obstacles,
            obs_catcher: false,
        }
    }
}

impl Default for WorldConfig {
    fn default() -> Self {
        WorldConfig {
            dynamics: Dynamics::Paper,
            dt: 0.1,
            arena_half: 1.0,
            chaser: BodySpec {
                radius: 0.075,
                max_speed: 1.0,
                accel: 3.0,
                turn_rate: 5.0,
                min_speed: 0.0,
            },
            target: BodySpec {
                radius: 0.05,
                max_speed: 1.3,
                accel: 4.0,
                turn_rate: 6.0,
                min_speed: 0.0,
            },
            obstacle_radius: 0.2,
            chasers: 3,
            obstacles: 2,
            mpe: MpeConfig::default(),
        }
    }
}

/// The most chasers a world holds (`world.chasers`, 2 to 8; the paper's 3).
pub const MAX_CHASERS: usize = 8;
/// The most obstacles a world holds (`world.obstacles`, 0 to 8; the paper's 2).
pub const MAX_OBSTACLES: usize = 8;
/// The most movers: chasers plus the target.
pub const MAX_MOVERS: usize = MAX_CHASERS + 1;
/// The most entities: movers, then obstacles.
pub const MAX_ENTITIES: usize = MAX_MOVERS + MAX_OBSTACLES;

/// How many of each body a world holds (`world.chasers`, `world.obstacles`). Entities are
/// indexed chasers `0..chasers`, target `chasers`, obstacles after it, as MPE2 orders them.
/// With them it fixes the observation's layout ([`crate::env::obs::obs_fields`]), and so it also
/// says whether that layout ends in the catcher flag (`task.obs_catcher`, set by
/// [`crate::config::Config::team`]; false from the world alone).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Team {
    pub chasers: usize,
    pub obstacles: usize,
    pub obs_catcher: bool,
}

impl Default for Team {
    /// The paper's world: 3 chasers, 2 obstacles.
    fn default() -> Self {
        Team {
            chasers: 3,
            obstacles: 2,
            obs_catcher: false,
        }
    }
}

impl Team {
    /// Index of the target among the movers.
    pub fn target(&self) -> usize {
        self.chasers
    }
    /// Chasers plus the target.
    pub fn movers(&self) -> usize {
        self.chasers + 1
    }
    /// Every entity: movers, then obstacles.
    pub fn entities(&self) -> usize {
        self.movers() + self.obstacles
    }
}
