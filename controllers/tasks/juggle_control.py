"""The juggler's controller: two hands (juggle_hand) on one throw program (juggle_program).

Every control tick (10 ms) it reads the balls, lets each hand's state machine plan, and sets the arm
servos. The servo arithmetic runs inside MuJoCo: each arm joint's actuator is a PD servo whose set point
is the actuator's activation, integrated from ctrl, so it ramps to the next tick's target instead of
stepping. Into that target goes the feed-forward of a simplified forward dynamics: the torque
M(q) qdd_d + c(q, qd) (mj_mulM on the step's mass matrix, plus qfrc_bias: gravity, Coriolis), the
kv dt qdd_d that implicit damping adds, and kv qd_d, divided by kp, so that
kp (act - q) - kv qd = tau_ff + kp (q_d - q) + kv (qd_d - qd). A controller made `ahead` forms that torque
at the state the arms are predicted to reach by the tick's end instead (_feed_forward_ahead).
Joint targets come from the analytic inverse kinematics, solved once per planned path for all the ticks
it covers (and 3 ms either side, for the velocity and acceleration). The per-tick Python is a handful of
array operations; planning happens at state changes and when a catch estimate moves.
"""
import mujoco
import numpy as np

from . import juggle_ik as ik
from . import juggle_patterns as jp
from .juggle_events import Recorder
from .juggle_hand import FOLLOW, Hand, follow_path
from .juggle_model import ARM_JOINTS, BALL_MASS, BALL_RADIUS, SEAT, SIDES
from .juggle_plan import G, ParabolaFit, descent_time, flight, flight_point, flight_speed, throw_velocity

RING = 512            # ticks of planned joint targets kept (5 s)
DERIV = 0.003         # s either side of a tick for the planned joint velocity and acceleration
FIT_SAMPLES = 3       # positions in the parabola fit (one per tick)
FIT_DELAY = 0.015     # s after the release before a position counts as free flight
CLEAR = 0.02          # m of clearance collision avoidance keeps between balls (each path is good to about 1 cm
#: near the hands, and a 3-to-5 from the cascade into the shower passed 1 cm under an arriving ball)
#: m below and above the catch height where the hand may meet a ball early or late, to catch it on time
CATCH_BAND = (-0.06, 0.08)
#: the release shifts collision avoidance tries, in ball radii along x: the paper's two radii, forward or
#: back, then three where two do not clear (a cascade's last 3 and the fountain's first 4 at the switch),
#: but not for a throw from rest: three or four swing 423's first throw too far forward (and 4413's), unless
#: the palm would strike a ball after a 5 or higher at two (35's first 5 rose through the 3 at its top)
AVOID_SHIFTS = (2, -2, 3, -3)
#: m: where no shift clears, the one taken is the first in AVOID_SHIFTS whose clearance is within this of the
#: best (the paths' accuracy, CLEAR): closer than that the prediction cannot tell them apart. Taking the best
#: outright let a 3 mm scatter (--variation 0.3) turn 423's first 4 back instead of forward, by 2 mm of
#: predicted clearance, and it struck the arriving 3 (forward it passes 1.8 cm clear)
AVOID_TIE = 0.01
#: s after a switch in which collision avoidance reads the balls in the air from their fitted flights (seen)
#: instead of their plans. The throws about a switch come from carries the new pattern's timing was not made
#: for (a pass caught and thrown on 0.19 s later), and a plan was 5 cm off by the next throw (441 into the
#: fountain: a 4 predicted 2 cm clear struck the falling 4). In a steady pattern the plans repeat each cycle,
#: and with them the shifts chosen, which is what its cycles were made with: from the fitted flights, 73's 7s
#: went forward, back, forward, and 193 of 358 siteswaps kept every ball instead of 208. 1 s keeps two
#: switches fewer (of 56) than 2 and 3 s
SWITCH_SETTLE = 2.0
#: m between the palm's centre (its seat) and any ball in the air while the palm follows a throw: the cup's
#: lips reach 5 cm out, a ball's surface 3.5 cm in
HAND_CLEAR = 0.09
FOLLOW_TAUS = np.linspace(0.0, FOLLOW, 6)   # s into the follow where the palm's clearance is checked
UNIT_TAUS = np.array([0.0, 1.0])   # s: two points of a flight, all a straight separation needs (closest_approach)
CATCH_OVER_TOP = 0.02  # m: how far over juggle_patterns.Z_CATCH_TOP an early ball may be met
HOLD_FORCE = BALL_MASS * (np.zeros(3) - G)   # load_force of a hand holding still


class JuggleController:
    signal_shapes = {"sig_ball_pos": None, "sig_ball_vel": None, "sig_hand_pos": (2, 3), "sig_holder": None,
                     "sig_pattern": ()}
    derived_signals = tuple(signal_shapes)

    def __init__(self, model, data, geo, program, n_balls, control_dt, scatter, ahead=False, avoid_early=False):
        self.model, self.data, self.geo, self.program = model, data, geo, program
        self.scatter = scatter                        # juggle_scatter.Scatter: each throw's variation
        self.ahead = ahead                            # the feed-forward at the tick's end (_feed_forward_ahead)
        self.avoid_early = avoid_early                # collision avoidance when a carry is planned (Hand._decide)
        self.dt, self.nb = control_dt, n_balls
        self.step_dt = model.opt.timestep
        self.signal_shapes = dict(self.signal_shapes, sig_ball_pos=(n_balls, 3), sig_ball_vel=(n_balls, 3),
                                  sig_holder=(n_balls,))
        self._resolve(model)
        # planned joint targets per tick, both arms side by side (left 0:5, right 5:10), with the servo's
        # damping terms of each (kv qd_d and kv dt qdd_d, formed once when planned, not every tick)
        self.q, self.qdd, self.kv_qd, self.kvdt_qdd = (np.zeros((RING, 10)) for _ in range(4))
        self.load_force = np.zeros((RING, 2, 3))     # m (a_d - g) of a held ball, per tick and hand
        self._jac = np.zeros((3, model.nv))
        self.filled = [-1, -1]
        self.overreach = [0.0, 0.0]                  # rad: how far each hand's last plan takes a joint past its range
        self.hist = np.zeros((FIT_SAMPLES, n_balls, 3))
        self.fit = ParabolaFit(FIT_SAMPLES, control_dt, self.step_dt)
        self.released = [-np.inf] * n_balls           # when each ball last left a hand
        self.planned = {}                             # ball: (t, p, v) of its planned flight
        self.bound = {}                               # ball: the beat its flight lands on (a catch for it)
        self.rec = Recorder(n_balls, model, self)
        self.events = self.rec.events
        # ahead: a scratch copy of the state for the feed-forward, whose qacc holds the arms' planned
        # accelerations, zero elsewhere (nothing steps it)
        self._scratch = mujoco.MjData(model) if ahead else None
        self._qacc = self._scratch.qacc if ahead else np.zeros(model.nv)
        self._mq = np.zeros(model.nv)
        self._views(data)
        self.schedule = []                            # (t, pattern index) switches asked for
        self.samples = 0
        self.hands = [Hand(0, self), Hand(1, self)]
        self.machines = [h.machine for h in self.hands]

    def _resolve(self, m):
        """Addresses by name, once: arm joints and actuators, fingers, balls, sites."""
        names = [[f"{j}_{s}" for j in ARM_JOINTS] for s in SIDES]
        self.arm_qpos = np.array([[m.jnt_qposadr[m.joint(n).id] for n in row] for row in names])
        self.arm_dof = np.array([m.jnt_dofadr[m.joint(n).id] for row in names for n in row])
        self.dof_slices = [slice(int(self.arm_dof[5 * h]), int(self.arm_dof[5 * h]) + 5) for h in (0, 1)]
        assert all(np.array_equal(np.arange(sl.start, sl.stop), self.arm_dof[5 * h:5 * h + 5])
                   for h, sl in enumerate(self.dof_slices))
        self.arm_act = np.array([m.actuator(n).id for row in names for n in row])
        self.act_adr = np.array([m.actuator_actadr[a] for a in self.arm_act])
        # each arm joint's range (the left arm's: the right mirrors its axes, so its angles share the range)
        self.q_low, self.q_high = (np.array([m.jnt_range[m.joint(n).id, i] for n in names[0]]) for i in (0, 1))
        self.kp = m.actuator_gainprm[self.arm_act, 0].copy()
        self.inv_kp = 1.0 / self.kp
        self.kv = -m.actuator_biasprm[self.arm_act, 2].copy()
        # implicitfast integrates the servo's damping implicitly, which acts as extra inertia kv dt on each
        # joint: the feed-forward carries it too, else every planned acceleration falls 2-8 % short (a
        # 5 from rest left with 0.1 m/s less across, 10 cm off where it lands)
        self.kv_dt = self.kv * m.opt.timestep
        self.fingers_act = [[m.actuator(f"{f}_{s}").id for f in ("finger", "thumb")] for s in SIDES]
        # (actuator, activation address) of finger and thumb, as ints: the tick reads them one by one
        self.finger_pairs = [[(int(a), int(m.actuator_actadr[a])) for a in side] for side in self.fingers_act]
        self.finger_goal, self.finger_rate = [0.0, 0.0], [0.0, 0.0]
        balls = [m.body(f"ball_{i}").id for i in range(self.nb)]
        self.ball_body = np.array(balls)
        self.ball_qpos = np.array([m.jnt_qposadr[m.body_jntadr[b]] + i for b in balls for i in range(3)])
        self.ball_dof = np.array([m.jnt_dofadr[m.body_jntadr[b]] + i for b in balls for i in range(3)])
        self.seat = [m.site(f"seat_{s}").id for s in SIDES]
        self.palm_site = [m.site(f"palm_centre_{s}").id for s in SIDES]

    def _views(self, d):
        """Views into MjData's arrays, made once: each `d.<field>` read builds a new numpy wrapper, and a
        fancy index copies, so the per-tick reads go through these instead (MjData never reallocates).
        Where addresses run consecutively the view is a slice; else it falls back to the index array."""
        self.ball_pos_view = _rows(d.qpos, self.ball_qpos, self.nb)
        self.ball_vel_view = _rows(d.qvel, self.ball_dof, self.nb)
        self._bias = d.qfrc_bias
        self._arm_q = self.arm_qpos.ravel()
        self._arm_act = _span(self.arm_act)
        self._act, self._act_span = d.act, _span(self.act_adr)
        self._ctrl = d.ctrl
        self._qacc_arm = [self._qacc[sl] for sl in self.dof_slices]
        self._target = np.zeros(len(self.arm_dof))    # the servo set points being built (10)
        self._hand_cols = [slice(5 * h, 5 * h + 5) for h in (0, 1)]
        self._jac_arm = [self._jac[:, sl] for sl in self.dof_slices]   # each arm's columns of the seat Jacobian

    # ------------------------------------------------------------------ the control tick
    def control(self, t):
        d = self.data
        hist = self.hist
        hist[:-1] = hist[1:]
        hist[-1] = d.qpos[self.ball_qpos].reshape(self.nb, 3) if self.ball_pos_view is None else self.ball_pos_view
        self.samples += 1
        if self.schedule and t >= self.schedule[0][0] - 1e-9:
            self.program.request(self.schedule.pop(0)[1])
        vel = d.qvel[self.ball_dof].reshape(self.nb, 3) if self.ball_vel_view is None else self.ball_vel_view
        self.rec.tick(t, hist[-1], vel)
        t_next = t + self.dt
        self.hands[0].tick(t, t_next)
        self.hands[1].tick(t, t_next)
        self._servo(int(t / self.dt + 0.5) + 1)
        self._fingers_tick()

    def _servo(self, k):
        """Set the arm servos to ramp to tick k's targets, feed-forward included (see the module doc).

        In place on preallocated vectors (this runs every tick); M qdd_d + c is formed over all dofs before
        the arm's entries are taken."""
        if self.filled[0] < k or self.filled[1] < k:
            self._hold(k)
        i = k % RING
        qdd, mq, target = self.qdd[i], self._mq, self._target
        self._qacc_arm[0][:] = qdd[:5]
        self._qacc_arm[1][:] = qdd[5:]
        if self.ahead:
            self._feed_forward_ahead(qdd, mq)
        else:
            mujoco.mj_mulM(self.model, self.data, mq, self._qacc)
            mq += self._bias
        mq.take(self.arm_dof, out=target)
        target += self.kvdt_qdd[i]
        for h in (0, 1):
            ball = self.hands[h].ball
            if ball is not None and self.rec.holder[ball] == h:
                target[self._hand_cols[h]] += self._ball_load(h, i)
        target += self.kv_qd[i]
        target *= self.inv_kp
        target += self.q[i]
        target -= self._act[self._act_span]
        self._ctrl[self._arm_act] = np.divide(target, self.dt, out=target)

    def _feed_forward_ahead(self, qdd, out):
        """M(q) qdd_d + c(q, qd) into `out` (all dofs) at the state the arms are predicted to reach by the
        tick's end, q + qd dt and qd + qdd_d dt (qdd: both arms' planned accelerations, already in the
        scratch's qacc), by MuJoCo's recursive Newton-Euler (mj_rne) on a scratch copy of the state.

        The set point, and this torque in it, arrives at the tick's end; formed at the tick's start, the
        torque lags the arm's motion by a tick, and a fast push falls behind its plan: 744's 7s left 0.07
        m/s back (ahead: 0.04 forward), its 4s 0.04 m/s back (ahead: 0.004), 441's 4s 0.055 m/s off on
        average (0.021). The patterns' other timings and clearances were made with the lag, though: ahead
        for every pattern, 235 of the 358 siteswaps of up to four throws that repeat no shorter one kept
        every ball for 30 s instead of 208, but 73, 636 and 036 lost theirs, and four switches into 441 a
        ball (a hand's follow, on its plan now, struck a 3 crossing at the top of its arc). So only a
        rehearsal in which no tempo kept every ball tries it (juggle_rehearsal)."""
        d, ahead, dt = self.data, self._scratch, self.dt
        ahead.qpos[:] = d.qpos
        ahead.qvel[:] = d.qvel
        arm_qd = d.qvel[self.arm_dof]
        ahead.qpos[self._arm_q] += arm_qd * dt
        ahead.qvel[self.arm_dof] = arm_qd + qdd * dt
        mujoco.mj_kinematics(self.model, ahead)
        mujoco.mj_comPos(self.model, ahead)
        mujoco.mj_comVel(self.model, ahead)
        mujoco.mj_rne(self.model, ahead, 1, out)

    def _ball_load(self, h, i):
        """Joint torques that carry a held ball's weight and inertia: J_seat^T m (a_d - g)."""
        mujoco.mj_jacSite(self.model, self.data, self._jac, None, self.seat[h])
        return self.load_force[i, h] @ self._jac_arm[h]

    def _hold(self, k):
        """Past the end of a plan that ends at rest: hold its last target."""
        for h in (0, 1):
            cols = slice(5 * h, 5 * h + 5)
            last = self.filled[h] % RING
            for j in range(self.filled[h] + 1, k + 1):
                r = j % RING
                self.q[r, cols] = self.q[last, cols]
                self.qdd[r, cols] = self.kv_qd[r, cols] = self.kvdt_qdd[r, cols] = 0.0
                self.load_force[r, h] = HOLD_FORCE
            self.filled[h] = max(self.filled[h], k)

    def plan(self, side, seg, t_from):
        """Joint targets for every tick `seg` covers from `t_from` on (and one past its end)."""
        k0 = int(np.ceil(t_from / self.dt - 1e-9))
        k1 = max(k0, int(np.floor(seg.t1 / self.dt + 1e-9)) + 1)
        ts = np.arange(k0, k1 + 1) * self.dt
        pts = seg.poly(np.concatenate([ts - DERIV, ts, ts + DERIV]))
        q = ik.solve(self.geo, pts, side).reshape(3, len(ts), 5)
        idx = np.arange(k0, k1 + 1) % RING
        cols = slice(5 * side, 5 * side + 5)
        qdd = (q[2] - 2 * q[1] + q[0]) / DERIV ** 2
        self.q[idx, cols] = q[1]
        self.overreach[side] = max(float((self.q_low - q[1]).max()), float((q[1] - self.q_high).max()))
        self.qdd[idx, cols] = qdd
        self.kv_qd[idx, cols] = self.kv[cols] * ((q[2] - q[0]) / (2 * DERIV))
        self.kvdt_qdd[idx, cols] = self.kv_dt[cols] * qdd
        p = pts.reshape(3, len(ts), 3)
        self.load_force[idx, side] = BALL_MASS * ((p[2] - 2 * p[1] + p[0]) / DERIV ** 2 - G)
        self.filled[side] = k1

    def fingers(self, side, angle, rate):
        """Send the hand's finger and thumb set points toward `angle` (degrees) at `rate` (deg/s)."""
        self.finger_goal[side] = np.radians(angle)
        self.finger_rate[side] = np.radians(rate)

    def _fingers_tick(self):
        """Each set point (the activation) moves toward its goal at no more than its rate, and lands on it
        at the tick's end."""
        act, ctrl, dt = self._act, self._ctrl, self.dt
        for side in (0, 1):
            goal, rate = self.finger_goal[side], self.finger_rate[side]
            for a, adr in self.finger_pairs[side]:
                ctrl[a] = min(rate, max(-rate, (goal - act[adr]) / dt))

    # ------------------------------------------------------------------ estimation and throws
    def seen(self, ball):
        """(time, position, velocity) of a ball in the air, as lists: from the parabola fitted to its last
        positions, or, just after the throw, from the throw as planned (None before its first throw)."""
        t = self.rec.now
        if self.samples >= FIT_SAMPLES and t - (FIT_SAMPLES - 1) * self.dt >= self.released[ball] + FIT_DELAY:
            p, v = self.fit(self.hist[:, ball])
            return t, p, v
        if ball in self.planned:
            t_ref, p, v = self.planned[ball]
            return t_ref, p.tolist(), v.tolist()
        return None

    def predict(self, ball, slot):
        """(catch time, ball centre, ball velocity) where the hand is to meet the ball for `slot`, from where
        it is seen to fly; None for a ball in a hand or not yet on its way to this catch (`bound`), which the
        hand meets at the catch as planned until it is thrown there. Plain floats: this runs every tick of
        every meet.

        A hand's catch commits its next throw before the recorder sees the ball seated: in 0156 the left hand
        caught a 6 to pass it on as a 1, and the right hand, idle since its 0, read the 6's flight into the
        left hand as the pass's, met it there, gave the ball up as missed, and the pass landed on it 0.4 s
        later and fell off. Of the 358 siteswaps of up to four throws that repeat no shorter one (30 s, with
        the rehearsal), 324 keep every ball at 1.75 m instead of 316 (the rotations of 0156 and 0174), none
        fewer; the cascade, shower, fountain, 441, 531 and the issue's schedule juggle as before, bit for bit."""
        if self.rec.holder[ball] >= 0 or self.bound.get(ball) != slot.k:
            return None
        seen = self.seen(ball)
        if seen is None:
            return None
        t_ref, p, v = seen
        z = (slot.catch_point[2] if slot.catch_point else jp.Z_BOTTOM + 0.2) + SEAT
        late = descent_time(p[2], v[2], z + CATCH_BAND[0], self.step_dt)
        if late is None:
            return None
        # no higher than a little over the highest catch: the hand would reach up into the ball
        top = max(z, jp.Z_CATCH_TOP * self.program.patterns[slot.pattern].size + SEAT + CATCH_OVER_TOP)
        early = descent_time(p[2], v[2], min(z + CATCH_BAND[1], top), self.step_dt)
        # phase correction at the catch: meet the ball on time, anywhere in the band around the catch height
        due = slot.catch_time - t_ref if slot.catch_time is not None else late
        tau = min(max(due, early if early is not None else 0.0), late)
        return t_ref + tau, flight_point(p, v, tau, self.step_dt), flight_speed(v, tau)

    def release_state(self, side, slot, at=None, shift=0.0, t_throw=None, rested=False):
        """Palm position, velocity and acceleration at the release of the throw on `slot`: at the pattern's
        release point or at `at` where the carry puts it, moved `shift` in x (collision avoidance), thrown
        at the beat's time or at `t_throw` (a ball caught too late to throw on time), and aimed at its catch
        or, under --variation, at the throw's own scatter about it (juggle_scatter).

        The palm arrives falling with gravity's acceleration, as the ball will (the meet's mirror), so the
        cup stops pushing at the release itself. Arriving at zero acceleration, it went on pushing the ball
        for some 25 ms into the follow, and a 5 left the hand off its line. A 1 (the hand drops away after
        it, PASS_PULL) and a throw from rest (`rested`: its push, juggle_patterns.rest_push, is timed for a
        path that ends at zero acceleration) arrive at zero."""
        p = self.program.patterns[slot.pattern]
        pos = np.array(jp.release_point(p, side, slot.arrives, slot.value) if at is None else at, dtype=float)
        pos[0] += shift
        target = self.program.slot(slot.k + slot.value)
        lift = np.array([0.0, 0.0, SEAT])
        span = target.catch_time - (self.program.throw_time(slot.k) if t_throw is None else t_throw)
        aim = np.array(target.catch_point) + lift
        scatter = self.scatter(slot.k)
        if scatter is not None:     # --variation: this throw's own aim and height
            aim, span = aim + scatter[0], span * scatter[1]
        acc = np.zeros(3) if rested or slot.value == 1 else G.copy()
        return pos, throw_velocity(pos + lift, aim, span, self.step_dt), acc

    def avoid(self, side, slot, release):
        """Collision avoidance: 0, or the x shift of the release that clears every ball in the air.

        The ballistic equations give the new ball's flight and each free ball's until it is caught (as
        planned, or as seen for SWITCH_SETTLE after a switch); if they pass closer than two radii (and
        CLEAR), the release moves by twice the ball radius in x (the paper's law), forward or back,
        whichever clears, else whichever clears more. The palm's follow must clear them too (HAND_CLEAR):
        after a fast throw it rises through where a crossing ball tops out."""
        if self.hands[side].ball is None:
            return 0.0     # an empty hand (its ball dropped on the way, 672 at 24 s) throws nothing to clear
        t0 = self.hands[side].t_release
        span = self.program.slot(slot.k + slot.value).catch_time - t0
        switches = self.program.transitions
        settling = bool(switches) and self.rec.now - switches[-1][0] <= SWITCH_SETTLE
        others = [(self.seen(b) if settling else self.planned[b], self.rec.catch_due.get(b, np.inf))
                  for b in range(self.nb)
                  if b != self.hands[side].ball and self.rec.holder[b] < 0 and b in self.planned]
        if not others:
            return 0.0
        rested = self.hands[side].rested

        def clearance(shift):
            state = release if not shift else self.release_state(side, slot, release[0], shift, t0, rested)
            return self._clearance(state, slot.value, t0, span, others)

        if min(clearance(0.0)) >= 0.0:
            return 0.0
        self.rec.avoided(t0, self.hands[side].ball)
        tries = [k * BALL_RADIUS for k in (AVOID_SHIFTS[:2] if rested else AVOID_SHIFTS)]
        scores = [clearance(x) for x in tries]
        good = [x for x, c in zip(tries, scores) if min(c) >= 0.0]
        if not good and rested and slot.value >= 5 and all(c[1] < 0.0 for c in scores):
            # the palm would strike a ball at two radii either way: a throw from rest may move further
            good = [k * BALL_RADIUS for k in AVOID_SHIFTS[2:] if min(clearance(k * BALL_RADIUS)) >= 0.0]
        if good:
            return good[0]
        best = max(c[0] for c in scores)
        return next(x for x, c in zip(tries, scores) if c[0] >= best - AVOID_TIE)

    def _clearance(self, release, value, t0, span, others):
        """(ball, palm) margins: how far beyond two radii and CLEAR the new ball's flight (`span` s, to its
        catch) comes to each other ball in the air before that one's catch (_ball_gap), and beyond
        HAND_CLEAR the palm's follow after it (negative: too close)."""
        lift = np.array([0.0, 0.0, SEAT])
        start = release[0] + lift
        palm = follow_path(t0, release, value).at(t0 + FOLLOW_TAUS) + lift
        ball_gap = hand_gap = np.inf
        for (t_ref, p, v), due in others:
            ball_gap = min(ball_gap, self._ball_gap((t0, start, release[1]), span, (t_ref, p, v), due))
            live = t0 + FOLLOW_TAUS < due
            if live.any():
                gap = np.linalg.norm(palm - flight(p, v, t0 + FOLLOW_TAUS - t_ref, self.step_dt), axis=1)
                hand_gap = min(hand_gap, gap[live].min())
        return ball_gap - 2 * BALL_RADIUS - CLEAR, hand_gap - HAND_CLEAR

    def _ball_gap(self, new, span, other, due):
        """The closest approach of the new ball's flight `new` (t0, position, velocity; `span` s long) to the
        flight `other` (t, position, velocity) before its catch at `due` (inf where `other` is caught first).

        Exact, every throw (closest_approach): sampled at 30 points of the new flight, as a steady pattern's
        avoidance was, it missed balls that crossed between two samples. 663's first 6, thrown at 0.51 s,
        struck a falling 3 70 ms later, between samples 45 ms apart: each of its rehearsal's ten tries lost
        a ball within 2.6 s, six within 0.65 s. Measured on the 358 siteswaps of up to four throws that
        repeat no shorter one (30 s, with the rehearsal): at 1.75 m 273 keep every ball instead of 271 (663,
        1245 and the rotations of 0457 and 4457 among the 13 more; 2675, 5357, 615 and 714 and their
        rotations among the 11 fewer); at 1.65 m 258 instead of 253 (14 more; 744, 447 and 474 among the 9
        fewer); at --variation 1 (seed 1) 244 instead of 220 (34 more; 10 fewer: 06, 46, 62, 423, 0646, 6662
        and their rotations). The cascade, shower, fountain, 441, 531 and the issue's schedule juggle as before,
        bit for bit."""
        (t0, p0, v0), (t_ref, p, v), dt = new, other, self.step_dt
        if due <= t0:
            return np.inf
        apart = flight(p0, v0, UNIT_TAUS, dt) - flight(p, v, t0 + UNIT_TAUS - t_ref, dt)
        return closest_approach(apart[0], apart[1] - apart[0], min(span, due - t0))

    def thrown(self, side, ball, slot, release, t):
        lift = np.array([0.0, 0.0, SEAT])
        self.planned[ball] = (t, release[0] + lift, release[1])
        self.released[ball] = t
        self.bound[ball] = slot.k + slot.value
        target = self.program.slot(slot.k + slot.value)
        self.rec.thrown(t, ball, side, target.catch_time)

    def check_catch(self, side, ball, t, t_catch):
        return self.rec.check_catch(side, ball, t, t_catch, self.data.site_xpos[self.seat[side]])

    # ------------------------------------------------------------------ trace
    def signals(self):
        return {}

    def derive(self, arrays):
        return self.rec.derive(arrays, self)


def closest_approach(offset, rate, end):
    """The least distance, over tau in [0, end], between two balls in free flight whose separation is
    offset + rate tau: under one gravity it changes linearly, so the closest approach is exact. Sampled 30
    times over the new ball's flight (31 ms apart), a 4 rising into a falling 5 head on at 7 m/s (531 into
    441) was 12.8 cm from it at the nearest sample, 7.8 cm at the closest approach; they passed 6.6 cm
    apart, and struck."""
    tau = min(max(-float(offset @ rate) / max(float(rate @ rate), 1e-12), 0.0), end)
    return float(np.linalg.norm(offset + rate * tau))


def _span(idx):
    """A slice for consecutive addresses (indexing with it gives a view, not a copy), else idx itself."""
    idx = np.asarray(idx)
    if len(idx) and np.array_equal(idx, np.arange(idx[0], idx[0] + len(idx))):
        return slice(int(idx[0]), int(idx[0]) + len(idx))
    return idx


def _rows(vec, idx, n):
    """An (n, 3) view of `vec` at the addresses idx (3 a row), when each row's are consecutive and the rows
    evenly spaced (the balls' free joints: position or linear velocity first); else None."""
    rows = np.asarray(idx).reshape(n, 3)
    start = int(rows[0, 0])
    step = int(rows[1, 0] - start) if n > 1 else 3
    if step < 3 or start + step * n > len(vec) or not np.array_equal(
            rows, start + step * np.arange(n)[:, None] + np.arange(3)):
        return None
    return vec[start:start + step * n].reshape(n, step)[:, :3]
