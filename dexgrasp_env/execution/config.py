"""Every setting of the scripted grasp execution, in one frozen dataclass."""

from __future__ import annotations

from dataclasses import dataclass, replace

from dexgrasp_env.errors import InvalidArgumentError, unknown_name

PRESET_DEFAULTS: dict[str, dict[str, float | None]] = {
    "default": {"squeeze_gain_kp": 1.5, "push_mass": None, "squeeze_torque_fraction": 1.0},
    "dexgraspbench": {"squeeze_gain_kp": 1.0, "push_mass": 0.1, "squeeze_torque_fraction": 0.0},
}
"""What ``None`` means for :class:`ExecutionConfig` fields, per physics preset: DexGraspBench's
squeeze target is ``grasp + J^T f / kp`` (gain 1) and its object weighs 0.1 kg; under
``default`` the squeeze gain is 1.5 (calibrated, see :class:`ExecutionConfig`) and the push uses
the object's real mass (None); the plan's squeeze is scaled up to the finger actuators' full range
under ``default`` (``squeeze_torque_fraction`` 1.0) and commanded as given under ``dexgraspbench``
(0.0, as DexGraspBench does)."""

GRASP_STYLES = ("scripted", "staged")
"""How the grasp is formed (:mod:`dexgrasp_env.execution.formation`): ``"scripted"`` is ours
(approach, close, squeeze, settle, minimum-jerk ramps, the squeeze at the state after closing),
``"staged"`` DexGraspBench's (pre-grasp -> grasp -> squeeze in 10 piecewise-constant stages each,
the squeeze at the planned ``q``, no settle)."""

PRESET_GRASP_STYLES: dict[str, str] = {"default": "scripted", "dexgraspbench": "staged"}
"""The grasp style of a protocol that follows the physics preset's (six_direction and tabletop:
DexGraspBench's tests form the grasp its way under its physics) when
``ExecutionConfig.grasp_style`` is None. The preset itself sets physics only; this table is the
one place that pairs it with a default style."""


@dataclass(frozen=True)
class ExecutionConfig:
    """Timings (s of sim time), distances (m), forces (N) and thresholds of grasp execution.

    Attributes:
        approach_time: move from the pre-grasp to the planned wrist pose, fingers open.
        close_time: fingers from open to the planned joints.
        squeeze_time: fingers from planned to squeezed targets.
        settle_time: hold the squeezed grasp before lifting / pushing.
        lift_time: wrist rise to ``lift_height``; hold_time: hold it there.
        pregrasp_backoff: distance (m) backed off along the approach direction (palm normal).
        squeeze_gain_kp: k x kp (unitless) of the squeeze ``theta <- theta + k J^T f``, with kp
            each finger servo's stiffness read from the model (10 N m / rad for the built-in
            hand). 1 would exactly produce f against a rigid contact; the compliant pads absorb
            part of the motion. None = the physics preset's (:data:`PRESET_DEFAULTS`): 1.5 under
            ``default``, 1.0 under ``dexgraspbench``. Calibrated by measurement
            (``tests/sim/test_sim_squeeze_forces.py``; 2026-12): a top-down pinch of the floating
            sugar box, pads on its faces, planned normal forces thumb / index / middle of
            2/1/1, 4/2/2, 6/3/3 and 8/4/4 N, the pads' contact normal forces summed with
            ``mj_contactForce`` after squeeze + settle. Under ``default`` the thumb received
            1.22 / 1.06 / 1.01 / 0.98 x its planned force at gain 1.5 (fingers within 0.03 of
            it), against 2.43 / 1.96 / 0.60 (torque-limited) at the former 3.5 and 0.91 / 0.76 /
            - / 0.68 at 1; under ``dexgraspbench`` (kp 5, stiff pads) gain 1 gave 1.19 / 1.06 /
            - / 0.99. Pads planned 4 mm inside the object add their preload on top (about 2 N).
        squeeze_torque_fraction: the plan's (balanced) squeeze is scaled by the largest factor
            s >= 1 that keeps every grasp-finger joint torque |J^T s f| within this fraction of
            its actuator's force range (:func:`dexgrasp_env.execution.squeeze.grip_scale`); 0 =
            command the plan's forces exactly; None = the preset's (1.0 under ``default``, 0.0
            under ``dexgraspbench``). Scaling a balanced squeeze keeps it balanced and only adds
            friction margin to every load the certificate checked (cones are convex). Why
            (docs/certificate.md, "Grip"): the certificate's squeeze is the smallest that carries
            the load in a rigid point-contact model, but position-servo fingers relax under load
            (normal forces fell 25-35 % from settle to hold) and MuJoCo's soft contacts share the
            load unevenly, torsion included; before each of the 21 lift failures of 147
            certified records one pad's elliptic cone was saturated. Measured on those records
            (``dexgrasp-dataset validate``, default physics, lift / six_direction): 126 / 123
            at 0 (the forces as planned), 132 / 129 at 1.0. Not applied to the default squeeze
            of a plan without forces.
        default_force: magnitude (N) of each pad's push towards the pads' centroid when the plan
            carries no forces. 8 N: with the squeeze now delivering what it is asked, this is
            the force the former 4 N at gain 3.5 delivered (about 2x); the hardcoded baseline
            lifts 37/60 evaluation trials with it, 34/60 with 4 N.
        lift_height: wrist (palm origin) height above the table at the end of the lift (m).
        lift_ratio: success needs the object to rise by this fraction of the wrist's rise.
        control_period: interval (s) between controller updates (mj_step runs in between).
        push_accel: push force = mass x push_accel (m/s^2) in six_direction.
        push_time: duration (s) of each push; push_mass: mass (kg) of the object during
            six_direction and tabletop (force = push_mass x push_accel); None = the preset's
            (the object's real mass under ``default``, DexGraspBench's 0.1 kg, i.e. 1 N, under
            ``dexgraspbench``).
        push_checks: the pose is checked this many times during each push (every
            push_time / push_checks s); the first failed check ends the test (DexGraspBench: 10).
        max_push_displacement (m), max_push_rotation (rad): six_direction and tabletop
            thresholds against the initial object pose (tabletop: raised by tabletop_lift).
        max_pregrasp_penetration: six_direction and tabletop fail a plan whose pre-grasp
            penetrates the object (tabletop: or the table), or the hand itself, by more than
            this (m), before simulating (DexGraspBench's rule).
        stage_time: duration (s) of each DexGraspBench interpolation stage (pre-grasp -> grasp,
            grasp -> squeeze, the tabletop lift), 10 piecewise-linear steps.
        tabletop_lift: rise (m) of the wrist in tabletop.
        grasp_style: how the grasp is formed, one of :data:`GRASP_STYLES`; None = the
            protocol's own default (``lift``: ``"scripted"``; ``six_direction`` and
            ``tabletop``: :data:`PRESET_GRASP_STYLES` of the physics preset), see
            :meth:`dexgrasp_env.execution.protocol.Protocol.configure`.
    """

    approach_time: float = 0.8
    close_time: float = 0.6
    squeeze_time: float = 0.4
    settle_time: float = 0.3
    lift_time: float = 2.0
    hold_time: float = 1.0
    pregrasp_backoff: float = 0.1
    squeeze_gain_kp: float | None = None
    squeeze_torque_fraction: float | None = None
    default_force: float = 8.0
    lift_height: float = 0.43
    lift_ratio: float = 0.8
    control_period: float = 0.02
    push_accel: float = 10.0
    push_time: float = 2.0
    push_mass: float | None = None
    push_checks: int = 10
    max_push_displacement: float = 0.05
    max_push_rotation: float = 0.2617993877991494  # 15 degrees
    max_pregrasp_penetration: float = 0.01
    stage_time: float = 0.4
    tabletop_lift: float = 0.1
    grasp_style: str | None = None

    def __post_init__(self) -> None:
        if self.grasp_style is not None and self.grasp_style not in GRASP_STYLES:
            raise unknown_name("grasp style", self.grasp_style, GRASP_STYLES)
        for name, value in vars(self).items():
            if value is None or name == "grasp_style":
                continue
            if not (value == value) or value < 0:  # NaN or negative
                raise InvalidArgumentError(f"ExecutionConfig.{name} must be >= 0, got {value}")
        if self.control_period <= 0:
            raise InvalidArgumentError(f"control_period must be > 0 s, got {self.control_period}")
        if self.push_mass is not None and self.push_mass <= 0:
            raise InvalidArgumentError(f"push_mass must be > 0 kg or None, got {self.push_mass}")
        if int(self.push_checks) != self.push_checks or self.push_checks < 1:
            raise InvalidArgumentError(f"push_checks must be an integer >= 1, got "
                                       f"{self.push_checks!r}")

    def for_preset(self, preset: str) -> ExecutionConfig:
        """A copy with every ``None`` field of :data:`PRESET_DEFAULTS` set to the preset's value
        (``push_mass`` stays None under ``default``: the object's real mass).

        Raises:
            UnknownNameError: ``preset`` is not a key of :data:`PRESET_DEFAULTS`.
        """
        if preset not in PRESET_DEFAULTS:
            raise unknown_name("physics preset", preset, PRESET_DEFAULTS)
        fill = {k: v for k, v in PRESET_DEFAULTS[preset].items() if getattr(self, k) is None}
        return replace(self, **fill)


__all__ = ["GRASP_STYLES", "PRESET_DEFAULTS", "PRESET_GRASP_STYLES", "ExecutionConfig"]
