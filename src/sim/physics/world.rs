//! One time step of the top view: the part on the belt, the fence and its
//! stops as one kinematic body, and the velocity solve that couples the
//! belt's friction with the contacts.
//!
//! Each step, at the poses it starts from:
//!
//! 1. parry finds the contact manifolds between the part's shape and the
//!    fence's (the slab and the two stops), *speculatively*: contacts up to
//!    the distance the bodies can close within the step are kept, and may
//!    close at most their gap, so nothing tunnels at any step size;
//! 2. one projected Gauss-Seidel solve finds the impulses, all together:
//!    - the belt's Coulomb friction at each support point, at most
//!      `mu_b g w_i dt` for pressure weight `w_i`, opposing the point's
//!      slip over the belt, zero slip when it can stick (a disk at each
//!      point, projected with the point's largest effective mass so that a
//!      clamped impulse opposes the slip exactly; the full 2x2 mass lets a
//!      part at rest creep);
//!    - each contact's normal impulse (nonnegative; it pushes out what
//!      penetrates, by a fraction of the depth) and its Coulomb friction
//!      `|t| <= mu_f n` against the fence's own motion;
//! 3. the part moves with the velocity found.
//!
//! Solving the belt together with the contacts matters: a split (belt
//! friction first, then the contacts) gives a part that can stick within a
//! step the impulse that stops its momentum, not the friction wrench of its
//! pressure distribution, and the pressure distribution is what stable
//! pushes are about. With the joint solve a long step is simply more
//! quasistatic.

use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query::{
    ContactManifold, ContactManifoldsWorkspace, DefaultQueryDispatcher, PersistentQueryDispatcher,
};
use parry2d_f64::shape::SharedShape;

use nalgebra::Vector3;

use crate::mechanics::PushFunction;
use crate::mechanics::tilt::{Stop, fence_frame};

use super::body::{Body, Support};
use super::solve::{Point, Problem, Row};

/// Standard gravity in the part's units (mm) per second squared.
pub const GRAVITY: f64 = 9810.0;

/// Which part of the fence a contact is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The fence's face.
    Face,
    /// The stop at the `+u` end.
    RightStop,
    /// The stop at the `-u` end.
    LeftStop,
}

/// The fence and its stops, in the fence frame (`u` along it from its
/// middle, `w` up from its face).
#[derive(Clone)]
pub struct FenceShape {
    /// The slab and the two stops.
    pub shape: SharedShape,
    /// Length of the face between the stops.
    pub len: f64,
    /// Thickness of the slab and the stops.
    pub thick: f64,
    /// Height of the stops above the face.
    pub stop_height: f64,
}

impl FenceShape {
    /// A fence of length `len` with stops `stop_height` high, for a part of
    /// largest radius `r_max`.
    pub fn new(len: f64, r_max: f64, stop_height: f64) -> FenceShape {
        let thick = 0.25 * r_max;
        let half = len / 2.0;
        let slab = SharedShape::cuboid(half + thick, thick / 2.0);
        let stop = SharedShape::cuboid(thick / 2.0, (stop_height + thick) / 2.0);
        let mid = (stop_height - thick) / 2.0;
        let shape = SharedShape::compound(vec![
            (Pose::translation(0.0, -thick / 2.0), slab),
            (Pose::translation(half + thick / 2.0, mid), stop.clone()),
            (Pose::translation(-half - thick / 2.0, mid), stop),
        ]);
        FenceShape {
            shape,
            len,
            thick,
            stop_height,
        }
    }
}

/// The height of the stops for `pf`'s part: as low as lets each stop do
/// its job on every stable edge, as the kinematic model's tilt limit has it
/// (DOMAIN.md): touch the part's extreme point along the fence, or, where
/// an edge of the part is the extreme, the point of that edge nearest the
/// center's height; and a tenth of the part's largest radius more. A
/// taller stop sweeps more of the belt when the fence turns.
pub fn stop_height(pf: &PushFunction, r_max: f64) -> f64 {
    let mut top: f64 = 0.0;
    for st in &pf.stable {
        let h = pf.radius(st.angle);
        for stop in [Stop::Left, Stop::Right] {
            let hull = fence_frame(pf, st.edge, stop);
            let far = hull.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = hull
                .iter()
                .filter(|p| p.x >= far - 1e-9 * r_max)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.y), b.max(p.y))
                });
            if lo.is_finite() {
                top = top.max(h.clamp(lo, hi));
            }
        }
    }
    top + 0.1 * r_max
}

/// One contact of a step.
#[derive(Debug, Clone, Copy)]
struct Contact {
    /// Arm from the part's center to the contact, world.
    r: Vector,
    /// Unit normal from the fence to the part.
    n: Vector,
    /// Gap (negative: depth).
    gap: f64,
    /// Velocity of the fence at the contact.
    vf: Vector,
    /// Accumulated impulses.
    jn: f64,
    jt: f64,
    side: Side,
    key: (u32, u32, u32),
}

/// What a step found.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepReport {
    /// Some contact pushed on the part.
    pub touching: bool,
    /// A stop pushed on the part: which.
    pub stop: Option<Side>,
    /// Total normal impulse of the face / dt.
    pub face_force: f64,
    /// Newton iterations the solve took.
    pub sweeps: usize,
    /// The deepest penetration after the step's start (>= 0).
    pub depth: f64,
    /// Contacts considered (touching or within reach).
    pub contacts: usize,
    /// A touching contact where the fence moves into the part faster than
    /// a tenth of the belt speed: the fence drives it.
    pub driven: bool,
}

/// The state of the part: its center of friction in the world, its
/// rotation (applied to part-frame offsets from the center), velocities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Center, world.
    pub c: Vector,
    /// Rotation, radians.
    pub rot: f64,
    /// Linear velocity.
    pub v: Vector,
    /// Angular velocity.
    pub w: f64,
}

/// The world of one run.
pub struct World<'a> {
    body: &'a Body,
    fence: FenceShape,
    /// The part.
    pub state: State,
    belt: Vector,
    mu_b: f64,
    mu_f: f64,
    support: Support,
    /// The solve's support points and contact rows (scratch).
    points: Vec<Point>,
    rows: Vec<Row>,
    contacts: Vec<Contact>,
    last: Vec<((u32, u32, u32), f64, f64)>,
    manifolds: Vec<ContactManifold<(), ()>>,
    workspace: Option<ContactManifoldsWorkspace>,
    last_dt: f64,
}

/// The solve's smoothing of `|slip|`, times the belt speed.
const EPS: f64 = 1e-6;
/// Contacts rest this far apart (times the part's largest radius): at
/// exactly zero distance the contact query's penetration step can fail to
/// find a normal, and the contact is lost.
const SKIN: f64 = 1e-4;
/// Fraction of a penetration (of the skin) pushed out per step.
const BAUMGARTE: f64 = 0.3;

impl<'a> World<'a> {
    /// A world with the part at `state`, the belt at speed `belt_speed`
    /// along `-y`, friction coefficients of the belt and the fence.
    pub fn new(
        body: &'a Body,
        fence: FenceShape,
        state: State,
        belt_speed: f64,
        mu_b: f64,
        mu_f: f64,
    ) -> World<'a> {
        World {
            body,
            fence,
            state,
            belt: Vector::new(0.0, -belt_speed),
            mu_b,
            mu_f,
            support: body.uniform.clone(),
            points: Vec::new(),
            rows: Vec::new(),
            contacts: Vec::new(),
            last: Vec::new(),
            manifolds: Vec::new(),
            workspace: None,
            last_dt: 0.0,
        }
    }

    /// The fence's shape.
    pub fn fence(&self) -> &FenceShape {
        &self.fence
    }

    /// Spread the belt's friction by `s` from now on.
    pub fn set_support(&mut self, s: &Support) {
        if *s != self.support {
            self.support = s.clone();
        }
    }

    /// The part's pose.
    pub fn pose(&self) -> Pose {
        Pose::new(self.state.c, self.state.rot)
    }

    /// The distance between the part and the fence at `fence` (0 when
    /// they touch or overlap).
    pub fn gap(&self, fence: &Pose) -> f64 {
        parry2d_f64::query::distance(&self.pose(), &*self.body.shape, fence, &*self.fence.shape)
            .map_or(0.0, |d| d.distance)
    }

    /// Advance by `dt` while the fence moves from pose `f0` to `f1`
    /// (rigidly, at constant speed).
    pub fn step(&mut self, dt: f64, f0: &Pose, f1: &Pose) -> StepReport {
        let body = self.body;
        let (im, ii) = (body.inv_mass, body.inv_inertia);
        let st = self.state;
        let part = self.pose();
        // Each fence point moves by the displacement f1 f0^-1 in the step.
        let disp = *f1 * f0.inverse();
        let fence_vel = |p: Vector| (disp.transform_point(p) - p) / dt;
        // How far the bodies can close in the step: the part's speed, the
        // fence's near the part, the belt's.
        let reach = (st.v.length() + st.w.abs() * body.r_max).max(self.belt.length())
            + fence_vel(st.c).length()
            + (fence_vel(st.c + Vector::new(body.r_max, 0.0)) - fence_vel(st.c)).length();
        let prediction = 2.0 * reach * dt + 1e-3 * body.r_max;
        let pos12 = part.inv_mul(f0);
        // Fresh manifolds each step: parry's persistence is made for small
        // motions between queries (it lost a resting contact after a long
        // step along the fence).
        self.manifolds.clear();
        self.workspace = None;
        let _ = DefaultQueryDispatcher.contact_manifolds(
            &pos12,
            &*body.shape,
            &*self.fence.shape,
            prediction,
            &mut self.manifolds,
            &mut self.workspace,
        );
        self.contacts.clear();
        let scale = dt / self.last_dt.max(1e-300);
        let mut depth: f64 = 0.0;
        for m in &self.manifolds {
            let sub1 = m.subshape_pos1().copied().unwrap_or(Pose::IDENTITY);
            let p1 = part * sub1;
            let n1 = p1.rotation * m.local_n1;
            let side = match m.subshape2 {
                1 => Side::RightStop,
                2 => Side::LeftStop,
                _ => Side::Face,
            };
            for (k, tc) in m.points.iter().enumerate() {
                let p = p1.transform_point(tc.local_p1);
                let r = p - st.c;
                let n = -n1;
                let key = (
                    m.subshape1,
                    m.subshape2,
                    tc.fid1.0 ^ (tc.fid2.0 << 8) ^ k as u32,
                );
                let (jn, jt) = self
                    .last
                    .iter()
                    .find(|(kk, _, _)| *kk == key)
                    .map_or((0.0, 0.0), |&(_, a, b)| (a * scale, b * scale));
                depth = depth.max(-tc.dist);
                self.contacts.push(Contact {
                    r,
                    n,
                    gap: tc.dist,
                    vf: fence_vel(p),
                    jn,
                    jt,
                    side,
                    key,
                });
            }
        }
        // The velocity solve (super::solve).
        let (sn, cs) = st.rot.sin_cos();
        let cap = self.mu_b * GRAVITY * dt / im;
        self.points.clear();
        self.points.extend(
            self.support
                .points
                .iter()
                .zip(&self.support.weights)
                .map(|(p, wt)| Point {
                    r: [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1]],
                    cap: cap * wt,
                }),
        );
        let skin = SKIN * body.r_max;
        self.rows.clear();
        self.rows.extend(self.contacts.iter().map(|c| {
            let e = c.gap - skin;
            let target = if e >= 0.0 {
                -e / dt
            } else {
                -BAUMGARTE * e / dt
            };
            let t = c.n.perp();
            Row {
                a: Vector3::new(c.n.x, c.n.y, c.r.perp_dot(c.n)),
                tau: target + c.n.dot(c.vf),
                d: Vector3::new(t.x, t.y, c.r.perp_dot(t)),
                e: t.dot(c.vf),
            }
        }));
        let warm: Vec<f64> = self.contacts.iter().map(|c| c.jn).collect();
        let problem = Problem {
            mass: Vector3::new(1.0 / im, 1.0 / im, 1.0 / ii),
            v0: Vector3::new(st.v.x, st.v.y, st.w),
            points: &self.points,
            belt: [self.belt.x, self.belt.y],
            eps: EPS * self.belt.length().max(1e-3 * body.r_max),
            rows: &self.rows,
            mu_f: self.mu_f,
        };
        let sol = problem.solve(&warm);
        for (c, (&n, &f)) in self
            .contacts
            .iter_mut()
            .zip(sol.normal.iter().zip(&sol.friction))
        {
            c.jn = n;
            c.jt = f;
        }
        let (v, w) = (Vector::new(sol.v[0], sol.v[1]), sol.v[2]);
        let sweeps = sol.iterations;
        let mut rep = StepReport {
            sweeps,
            depth,
            contacts: self.contacts.len(),
            ..StepReport::default()
        };
        for c in &self.contacts {
            if c.jn > 0.0 {
                rep.touching = true;
                rep.driven |= c.n.dot(c.vf) > 0.1 * self.belt.length();
                match c.side {
                    Side::Face => rep.face_force += c.jn / dt,
                    s => rep.stop = Some(s),
                }
            }
        }
        self.last.clear();
        self.last
            .extend(self.contacts.iter().map(|c| (c.key, c.jn, c.jt)));
        self.last_dt = dt;
        self.state = State {
            c: st.c + v * dt,
            rot: st.rot + w * dt,
            v,
            w,
        };
        rep
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::part::Part;

    fn body(v: &[[f64; 2]]) -> Body {
        let p = Part::new("t", v, None).unwrap();
        let pf = PushFunction::from_part(&p).unwrap();
        Body::of(&p, &pf).unwrap()
    }

    /// A 40 x 20 box resting on its long edge on a fence at `tilt`
    /// (radians, CW positive) with the center `u` along it.
    fn on_fence(tilt: f64, u: f64) -> State {
        let a = -tilt;
        let (s, c) = a.sin_cos();
        State {
            c: Vector::new(c * u - s * 10.0, s * u + c * 10.0),
            rot: a,
            v: Vector::ZERO,
            w: 0.0,
        }
    }

    const BOX: [[f64; 2]; 4] = [[0.0, 0.0], [40.0, 0.0], [40.0, 20.0], [0.0, 20.0]];

    #[test]
    fn a_part_pressed_on_a_still_fence_stays_put_at_any_step() {
        let b = body(&BOX);
        for dt in [0.001, 0.01, 0.1] {
            let fence = FenceShape::new(300.0, b.r_max, b.r_max);
            let mut w = World::new(&b, fence, on_fence(0.0, 30.0), 20.0, 0.3, 0.2);
            let f = Pose::IDENTITY;
            // It settles at the contacts' skin, then stays.
            for _ in 0..100 {
                w.step(dt, &f, &f);
            }
            assert!((w.state.c.y - 10.0 - SKIN * b.r_max).abs() < 1e-6);
            let s0 = w.state;
            let mut t = 0.0;
            while t < 10.0 {
                let r = w.step(dt, &f, &f);
                assert!(r.touching);
                t += dt;
            }
            let s = w.state;
            assert!(
                (s.c - s0.c).length() < 1e-5,
                "dt {dt}: moved {:?}",
                s.c - s0.c
            );
            assert!(
                (s.rot - s0.rot).abs() < 1e-7,
                "dt {dt}: turned {}",
                s.rot - s0.rot
            );
        }
    }

    #[test]
    fn a_free_part_drifts_with_the_belt() {
        let b = body(&BOX);
        let fence = FenceShape::new(300.0, b.r_max, b.r_max);
        let mut st = on_fence(0.0, 30.0);
        st.c.y += 100.0;
        st.v = Vector::new(5.0, 0.0);
        st.w = 0.3;
        let mut w = World::new(&b, fence, st, 20.0, 0.3, 0.2);
        let f = Pose::IDENTITY;
        for _ in 0..20 {
            w.step(0.005, &f, &f);
        }
        assert!((w.state.v - Vector::new(0.0, -20.0)).length() < 1e-9);
        assert!(w.state.w.abs() < 1e-9);
    }

    /// On a fence tilted by `phi`, a part slides at `v (sin phi - mu cos
    /// phi)` along it (force balance; DOMAIN.md's `v sin phi` without
    /// fence friction), not turning.
    #[test]
    fn a_part_slides_down_a_tilted_fence_at_the_force_balance_speed() {
        let b = body(&BOX);
        let phi: f64 = 0.5;
        for (mu, dt) in [(0.0, 0.01), (0.2, 0.01), (0.2, 0.05), (0.0, 0.002)] {
            let fence = FenceShape::new(600.0, b.r_max, b.r_max);
            let st = on_fence(phi, -100.0);
            let mut w = World::new(&b, fence, st, 20.0, 0.3, mu);
            let f = Pose::rotation(-phi);
            let mut t = 0.0;
            while t < 1.0 {
                w.step(dt, &f, &f);
                t += dt;
            }
            let along = Vector::new(phi.cos(), -phi.sin());
            let speed = w.state.v.dot(along);
            let want = 20.0 * (phi.sin() - mu * phi.cos());
            assert!(
                (speed - want).abs() < 1e-3 * want,
                "mu {mu} dt {dt}: {speed} vs {want}"
            );
            assert!(
                (w.state.rot + phi).abs() < 1e-6,
                "turned {}",
                w.state.rot + phi
            );
        }
    }
}
