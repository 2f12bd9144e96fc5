"""
tetraj core (C++): robot, path, IK along the path, profile, evaluation and PSO. SI units, radians, modified D-H; trajectories are samples x joints.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ActiveBound', 'ArcSegment', 'Binding', 'BoundHandling', 'BoundOptions', 'BoundProblem', 'BranchCandidate', 'BranchChoice', 'ClothoidSegment', 'ConstantOrientation', 'ConstraintHandling', 'CornerBlendInfo', 'CornerBlendKind', 'CruiseMode', 'DhRow', 'Error', 'Evaluation', 'FeasibleLimits', 'IkBranch', 'IkOptions', 'IkResult', 'IkTask', 'InputError', 'InterpolatedOrientation', 'JointFrame', 'JointLimits', 'JointPath', 'JointPathDiagnostics', 'JointPathTable', 'JunctionBlendInfo', 'LineSegment', 'LinkInertia', 'MAX_EXPORT_SAMPLES', 'MAX_TOPP_GRIDPOINTS', 'MAX_TRAJECTORY_SAMPLES', 'MAX_VERIFY_FACTOR', 'Mode', 'Orientation', 'OrientationPoint', 'PATH_MAX_GAP', 'PATH_MAX_TURN', 'Path', 'PathCoefficients', 'PathError', 'PathPoint', 'PathSample', 'PlanOptions', 'PlanResult', 'Pose', 'PoseRotation', 'PoseRow', 'PoseTable', 'Problem', 'ProblemOptions', 'Profile', 'ProfileState', 'PsoOptions', 'PsoResult', 'RedundancyObjective', 'RobotModel', 'RobotSolver', 'RobotSpec', 'SeamWindow', 'Segment', 'SegmentJoint', 'TimingBox', 'TimingEvaluation', 'ToppFriction', 'ToppRows', 'Trajectory', 'TrajectorySampler', 'UniformMode', 'UrdfChain', 'UrdfOptions', 'active_box_bound', 'always_cruising', 'blend_line_arc_junctions', 'blend_waypoints', 'bound_grid', 'bound_problem', 'box_violation', 'branch_seeds', 'canonical_rows', 'check_topp_gridpoints', 'cruise_speed_cap', 'cruise_speed_range', 'csv_text', 'default_t_max', 'evaluate_timing', 'feasible_limits', 'joint_derivatives', 'joint_third_derivative', 'optimize', 'parse_pose_csv', 'parse_pose_json', 'path_coefficients', 'path_from_poses', 'read_pose_csv', 'read_pose_file', 'robot_from_urdf_file', 'robot_from_urdf_string', 'rot_x', 'rot_y', 'rot_z', 'rpy', 'rpy_angles', 'seam_lead', 'seam_window', 'solve_ik', 'tangent_continuity', 'trajectory_samples', 'uniform_shares', 'verification_samples']
class Error(RuntimeError):
    pass
class InputError(Error, ValueError):
    """
    Bad input (a C++ tetraj::InputError or std::invalid_argument): the message names the field, the value and what was expected. Attributes: field (the C++ field path, e.g. 'TimingBox.alpha2', or None) and detail (the message without the field).
    """
    detail = None
    field = None
class PathError(Error, ValueError):
    """
    The robot cannot follow the path; attributes s [m], segment and joint (0-based, -1: none) say where.
    """
class Pose:
    """
    Rigid transform: x_parent = R x_child + p.
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: R p.
        """
    def __mul__(self, other: Pose) -> Pose:
        """
        Composition: (a * b) maps frame-b points into a's parent frame (R = a.R b.R, p = a.R b.p + a.p).
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    def matrix(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
        """
        Homogeneous transform (4,4).
        """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        Rotation matrix (3,3) (default identity).
        """
    @R.setter
    def R(self, arg1: typing.Any) -> None:
        ...
    @property
    def p(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Translation (3,) [m] (default 0).
        """
    @p.setter
    def p(self, arg1: typing.Any) -> None:
        ...
class DhRow:
    """
    Modified (Craig) D-H row: RotX(alpha) TransX(a) RotZ(q + theta_offset) TransZ(d).
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: alpha a d theta_offset.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def a(self) -> float:
        """
        a_{i-1} [m]
        """
    @a.setter
    def a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def alpha(self) -> float:
        """
        alpha_{i-1} [rad]
        """
    @alpha.setter
    def alpha(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def d(self) -> float:
        """
        d_i [m]
        """
    @d.setter
    def d(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def theta_offset(self) -> float:
        """
        added to q_i [rad]
        """
    @theta_offset.setter
    def theta_offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class JointFrame:
    """
    General revolute joint (as in URDF): link frame i = link frame i-1 * origin * Rot(axis, q_i).
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: origin axis.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def axis(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Unit rotation axis in joint frame i, (3,).
        """
    @axis.setter
    def axis(self, arg1: typing.Any) -> None:
        ...
    @property
    def origin(self) -> Pose:
        """
        Joint frame i in link frame i-1 (Pose).
        """
    @origin.setter
    def origin(self, arg0: Pose) -> None:
        ...
class LinkInertia:
    """
    Mass [kg], centre of mass in link frame i [m], inertia about it [kg m^2].
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: mass com inertia.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def com(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        centre of mass (3,) in link frame i [m]
        """
    @com.setter
    def com(self, arg1: typing.Any) -> None:
        ...
    @property
    def inertia(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        """
        (3,3) about the centre of mass, link frame axes [kg m^2]
        """
    @inertia.setter
    def inertia(self, arg1: typing.Any) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        [kg]
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class JointLimits:
    """
    Per-joint bounds |qd| [rad/s], |qdd| [rad/s^2], |tau| [N m], viscous mu [N m s/rad], position limits [rad], |q'''| [rad/s^3] (inf: none).
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: qd_max qdd_max tau_max viscous q_min q_max jerk_max.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def jerk_max(self) -> float:
        """
        |q'''| bound [rad/s^3]; inf: no jerk limit
        """
    @jerk_max.setter
    def jerk_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def q_max(self) -> float:
        ...
    @q_max.setter
    def q_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def q_min(self) -> float:
        ...
    @q_min.setter
    def q_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def qd_max(self) -> float:
        ...
    @qd_max.setter
    def qd_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def qdd_max(self) -> float:
        ...
    @qdd_max.setter
    def qdd_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_max(self) -> float:
        ...
    @tau_max.setter
    def tau_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous(self) -> float:
        ...
    @viscous.setter
    def viscous(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RobotSpec:
    """
    Everything that defines a robot (plain values; validated by RobotModel). Exactly one of dh (modified D-H rows) and frames (general joints) is non-empty.
    """
    name: str
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def dh(self) -> list[DhRow]:
        ...
    @dh.setter
    def dh(self, arg0: collections.abc.Sequence[DhRow]) -> None:
        ...
    @property
    def dof(self) -> int:
        """
        Number of joints n.
        """
    @property
    def frames(self) -> list[JointFrame]:
        """
        General joints (JointFrame), or empty when dh is used.
        """
    @frames.setter
    def frames(self, arg0: collections.abc.Sequence[JointFrame]) -> None:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (3,) [m/s^2], base frame
        """
    @gravity.setter
    def gravity(self, arg1: typing.Any) -> None:
        ...
    @property
    def joints(self) -> list[JointLimits]:
        ...
    @joints.setter
    def joints(self, arg0: collections.abc.Sequence[JointLimits]) -> None:
        ...
    @property
    def links(self) -> list[LinkInertia]:
        ...
    @links.setter
    def links(self, arg0: collections.abc.Sequence[LinkInertia]) -> None:
        ...
    @property
    def payload(self) -> LinkInertia:
        """
        Payload carried by the tool (LinkInertia in the TOOL frame; mass 0: none), composed onto the last link.
        """
    @payload.setter
    def payload(self, arg0: LinkInertia) -> None:
        ...
    @property
    def tool(self) -> Pose:
        """
        Tool frame in the last link frame.
        """
    @tool.setter
    def tool(self, arg0: Pose) -> None:
        ...
class RobotModel:
    """
    Immutable, validated robot model.
    """
    def __init__(self, spec: RobotSpec) -> None:
        """
        Raises ValueError naming the bad field.
        """
    def jerk_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) [rad/s^3] (inf: no limit)
        """
    def qd_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) [rad/s]
        """
    def qdd_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) [rad/s^2]
        """
    def tau_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) [N m]
        """
    def viscous(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) [N m s/rad]
        """
    @property
    def dof(self) -> int:
        ...
    @property
    def has_jerk_limit(self) -> bool:
        """
        some joint has a finite jerk_max
        """
    @property
    def spec(self) -> RobotSpec:
        """
        A copy of the validated RobotSpec (editing it leaves the immutable model unchanged).
        """
class RobotSolver:
    """
    Kinematics and dynamics (KDL); one per thread.
    """
    def __init__(self, model: RobotModel) -> None:
        ...
    def fk(self, q: typing.Any) -> Pose:
        """
        Tool pose in the base frame; q (n,) [rad].
        """
    def gravity_torque(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        G(q), the holding torque, (n,) [N m].
        """
    def inverse_dynamics(self, q: typing.Any, qd: typing.Any, qdd: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        Eq. (1): rnea + mu qd, (n,) [N m].
        """
    def jacobian(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, n]"]:
        """
        Geometric Jacobian (6,n) [v; w], base frame, tool point.
        """
    def jacobian_dot(self, q: typing.Any, qd: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, n]"]:
        """
        The matrix Jdot(q, qd), (6,n).
        """
    def jdot_qdot(self, q: typing.Any, qd: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[6, 1]"]:
        """
        Jdot(q, qd) qd, (6,).
        """
    def link_pose(self, q: typing.Any, i: typing.SupportsInt | typing.SupportsIndex) -> Pose:
        """
        Pose of link frame i (0 = base).
        """
    def mass_matrix(self, q: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M(q), (n,n) [kg m^2].
        """
    def rnea(self, q: typing.Any, qd: typing.Any, qdd: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        M qdd + C qd + G (no friction), (n,) [N m].
        """
    @property
    def dof(self) -> int:
        ...
class UrdfOptions:
    """
    How robot_from_urdf_* reads a URDF.
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults. Positional: base_link tip_link ignore_coulomb_friction.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def base_link(self) -> str:
        """
        Link that becomes the base frame.
        """
    @base_link.setter
    def base_link(self, arg0: str) -> None:
        ...
    @property
    def ignore_coulomb_friction(self) -> bool:
        """
        Drop a nonzero <dynamics friction> instead of refusing it.
        """
    @ignore_coulomb_friction.setter
    def ignore_coulomb_friction(self, arg0: bool) -> None:
        ...
    @property
    def tip_link(self) -> str:
        """
        Link whose frame becomes the tool frame.
        """
    @tip_link.setter
    def tip_link(self, arg0: str) -> None:
        ...
class UrdfChain:
    """
    A chain read from a URDF: general-form RobotSpec and the URDF names.
    """
    @property
    def dropped_links(self) -> list[str]:
        """
        Links behind moving joints off the chain: their mass is not in the model.
        """
    @property
    def joint_names(self) -> list[str]:
        """
        URDF names of the n moving joints, base to tip.
        """
    @property
    def link_names(self) -> list[str]:
        """
        URDF child link of each moving joint.
        """
    @property
    def spec(self) -> RobotSpec:
        """
        RobotSpec with frames (not dh); qdd_max is +inf (not in URDF).
        """
class CornerBlendKind:
    """
    How corners are blended: arc (tangent arcs), g2 (clothoid pairs).
    
    Members:
    
      arc
    
      g2
    """
    __members__: typing.ClassVar[dict[str, CornerBlendKind]]
    arc: typing.ClassVar[CornerBlendKind]
    g2: typing.ClassVar[CornerBlendKind]
    names: typing.ClassVar[tuple] = ('arc', 'g2')
    @typing.overload
    def __eq__(self, other: CornerBlendKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CornerBlendKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PoseRotation:
    """
    The rotation columns of a pose file: quaternion or rpy.
    
    Members:
    
      quaternion
    
      rpy
    """
    __members__: typing.ClassVar[dict[str, PoseRotation]]
    names: typing.ClassVar[tuple] = ('quaternion', 'rpy')
    quaternion: typing.ClassVar[PoseRotation]
    rpy: typing.ClassVar[PoseRotation]
    @typing.overload
    def __eq__(self, other: PoseRotation) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PoseRotation) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class IkTask:
    """
    What the tool follows: pose (6-D) or tool_axis (5-D, free about tool z).
    
    Members:
    
      pose
    
      tool_axis
    """
    __members__: typing.ClassVar[dict[str, IkTask]]
    names: typing.ClassVar[tuple] = ('pose', 'tool_axis')
    pose: typing.ClassVar[IkTask]
    tool_axis: typing.ClassVar[IkTask]
    @typing.overload
    def __eq__(self, other: IkTask) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: IkTask) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RedundancyObjective:
    """
    Secondary objective of a redundant robot: rest_posture, joint_limits, manipulability or none.
    
    Members:
    
      rest_posture
    
      joint_limits
    
      manipulability
    
      none
    """
    __members__: typing.ClassVar[dict[str, RedundancyObjective]]
    joint_limits: typing.ClassVar[RedundancyObjective]
    manipulability: typing.ClassVar[RedundancyObjective]
    names: typing.ClassVar[tuple] = ('rest_posture', 'joint_limits', 'manipulability', 'none')
    none: typing.ClassVar[RedundancyObjective]
    rest_posture: typing.ClassVar[RedundancyObjective]
    @typing.overload
    def __eq__(self, other: RedundancyObjective) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: RedundancyObjective) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class IkBranch:
    """
    The IK branch chosen without a seed: auto (best joint-limit margin), elbow_up, elbow_down, wrist_positive or wrist_negative (docs/robots.md).
    
    Members:
    
      auto
    
      elbow_up
    
      elbow_down
    
      wrist_positive
    
      wrist_negative
    """
    __members__: typing.ClassVar[dict[str, IkBranch]]
    auto: typing.ClassVar[IkBranch]
    elbow_down: typing.ClassVar[IkBranch]
    elbow_up: typing.ClassVar[IkBranch]
    names: typing.ClassVar[tuple] = ('auto', 'elbow_up', 'elbow_down', 'wrist_positive', 'wrist_negative')
    wrist_negative: typing.ClassVar[IkBranch]
    wrist_positive: typing.ClassVar[IkBranch]
    @typing.overload
    def __eq__(self, other: IkBranch) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: IkBranch) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PathPoint:
    """
    P(s) [m], P'(s), P''(s) [1/m], P'''(s) [1/m^2].
    """
    @property
    def dddp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def ddp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def dp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def p(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class Segment:
    """
    A path segment parameterised by its arc length u [m].
    """
    def eval(self, u: typing.SupportsFloat | typing.SupportsIndex) -> PathPoint:
        ...
    def kind(self) -> str:
        ...
    def length(self) -> float:
        ...
class LineSegment(Segment):
    """
    Straight line (eq. 13).
    """
    def __init__(self, start: typing.Any, end: typing.Any) -> None:
        """
        start, end (3,) [m].
        """
    @property
    def end(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class ArcSegment(Segment):
    """
    Circular arc (eq. 14) about the unit normal, angle > 0.
    """
    @staticmethod
    def through(start: typing.Any, via: typing.Any, end: typing.Any) -> ArcSegment:
        """
        The arc from `start` through `via` to `end` (points (3,) [m]) on their circumscribed circle; ValueError for coincident or collinear points.
        """
    def __init__(self, centre: typing.Any, start: typing.Any, normal: typing.Any, angle: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        centre, start (3,) [m], normal (3,), angle [rad].
        """
    @property
    def angle(self) -> float:
        ...
    @property
    def centre(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def radius(self) -> float:
        ...
class ClothoidSegment(Segment):
    """
    Clothoid (Euler spiral): curvature kappa0 + rate u along its arc length u, in the plane of the unit tangent and normal at its start.
    """
    def __init__(self, start: typing.Any, tangent: typing.Any, normal: typing.Any, kappa0: typing.SupportsFloat | typing.SupportsIndex, rate: typing.SupportsFloat | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        start (3,) [m], unit tangent and normal (3,), kappa0 [1/m], rate [1/m^2], length [m].
        """
    def curvature(self, u: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        kappa0 + rate u [1/m].
        """
    @property
    def kappa0(self) -> float:
        ...
    @property
    def rate(self) -> float:
        ...
class JunctionBlendInfo:
    """
    One G2 line/arc transition (blend_line_arc_junctions).
    """
    @property
    def beta(self) -> float:
        """
        of arc replaced [rad]
        """
    @property
    def deviation(self) -> float:
        """
        largest distance from the line and circle [m] (sampled)
        """
    @property
    def junction(self) -> int:
        """
        k: between input segments k and k+1
        """
    @property
    def kappa_min(self) -> float:
        """
        curvature between the two clothoids [1/m]
        """
    @property
    def length(self) -> float:
        """
        of line replaced [m]
        """
class CornerBlendInfo:
    """
    One blended corner (Path.corner_blends).
    """
    @property
    def deviation(self) -> float:
        """
        from the corner point to the blend [m]
        """
    @property
    def kind(self) -> str:
        """
        'arc' or 'g2'
        """
    @property
    def length(self) -> float:
        """
        arc length of the blend [m]
        """
    @property
    def max_curvature(self) -> float:
        """
        [1/m]
        """
    @property
    def tangent_length(self) -> float:
        """
        from the corner point to where the blend leaves each edge [m]
        """
    @property
    def turn(self) -> float:
        """
        turn angle [rad]
        """
    @property
    def waypoint(self) -> int:
        """
        index of the corner point
        """
class OrientationPoint:
    """
    R (3,3), w1 = omega'(s) [rad/m], w2 = omega''(s) [rad/m^2].
    """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def w1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def w2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def w3(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class Orientation:
    """
    Tool orientation law along the path.
    """
    def kind(self) -> str:
        ...
class ConstantOrientation(Orientation):
    def __init__(self, R: typing.Any) -> None:
        """
        R (3,3), a rotation matrix.
        """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
class InterpolatedOrientation(Orientation):
    """
    Orientation interpolated between keys: on [s_i, s_i+1], R = Exp(lambda(sigma) a_i) R_i about the fixed base-frame axis a_i = R_i Log(R_i^T R_i+1), lambda the quintic smoothstep (C2; w1 = w2 = 0 at the keys); constant before the first and after the last key.
    """
    def __init__(self, s: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], R: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]]) -> None:
        """
        s: (m,) increasing key arc lengths [m]; R: m rotation matrices (3,3).
        """
    def eval(self, s: typing.SupportsFloat | typing.SupportsIndex, segment: typing.SupportsInt | typing.SupportsIndex = 0) -> OrientationPoint:
        """
        R, w1 = omega'(s) [rad/m], w2 = omega''(s) [rad/m^2] at arc length s [m].
        """
    @property
    def key_angles(self) -> list[float]:
        """
        Rotation angle between consecutive keys [rad], (m-1,).
        """
    @property
    def key_rotations(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
        ...
    @property
    def key_s(self) -> list[float]:
        ...
class SegmentJoint:
    """
    How segments k and k+1 meet (see tangent_continuity).
    """
    @property
    def angle(self) -> float:
        """
        angle between the tangents [rad]
        """
    @property
    def curvature_jump(self) -> float:
        """
        |P''(end of k) - P''(start of k+1)| [1/m]
        """
    @property
    def gap(self) -> float:
        """
        distance between the end of k and the start of k+1 [m]
        """
    @property
    def index(self) -> int:
        """
        k (0-based)
        """
    @property
    def ok(self) -> bool:
        """
        whether Path accepts this joint (gap <= PATH_MAX_GAP, angle <= PATH_MAX_TURN)
        """
    @property
    def s(self) -> float:
        """
        arc length of the joint [m]
        """
class PathSample:
    """
    Position, orientation and their s-derivatives at s on a segment.
    """
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def dddp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def ddp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def dp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def p(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def s(self) -> float:
        ...
    @property
    def segment(self) -> int:
        ...
    @property
    def w1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def w2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def w3(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class Path:
    """
    Tangent-continuous chain of segments with an orientation law; s is arc length [m].
    """
    @staticmethod
    @typing.overload
    def from_waypoints(points: typing.Any, radii: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], closed: bool, orientation: Orientation, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Path:
        """
        3-D polyline (k,3) [m] with a tangent arc per corner; radii [m]: one per corner (k-2 open, k closed), 0 allowed at straight corners.
        """
    @staticmethod
    @typing.overload
    def from_waypoints(points: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, closed: bool, orientation: Orientation, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Path:
        """
        The same with one blend radius [m] for every corner.
        """
    @staticmethod
    def rounded_polygon(corners: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, closed: bool, orientation: Orientation, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Path:
        """
        Polygon (k,3) [m] with corners rounded by tangent arcs of `radius` [m]; a closed one starts at the tangent point after corners[0] (the paper's P11).
        """
    def __init__(self, segments: collections.abc.Sequence[Segment], orientation: Orientation) -> None:
        ...
    def eval(self, s: typing.SupportsFloat | typing.SupportsIndex) -> PathSample:
        ...
    def eval_on(self, segment: typing.SupportsInt | typing.SupportsIndex, s: typing.SupportsFloat | typing.SupportsIndex) -> PathSample:
        """
        One-sided at the segment's ends.
        """
    def segment(self, k: typing.SupportsInt | typing.SupportsIndex) -> Segment:
        ...
    def segment_index(self, s: typing.SupportsFloat | typing.SupportsIndex) -> int:
        ...
    def segments(self) -> list[Segment]:
        """
        The segments (shared with the path).
        """
    def with_leads(self, lead_in: typing.SupportsFloat | typing.SupportsIndex | collections.abc.Sequence[Segment], lead_out: typing.SupportsFloat | typing.SupportsIndex | collections.abc.Sequence[Segment]) -> Path:
        """
        This path (the seam) with a lead-in and a lead-out: each a length [m] (a line tangent to the seam's end; 0: none) or a list of segments ending at the seam's start / starting at its end, tangent to it; the tool orientation held on them.
        """
    def with_orientation(self, orientation: Orientation) -> Path:
        """
        The same geometry with another orientation law.
        """
    @property
    def boundaries(self) -> list[float]:
        ...
    @property
    def corner_blends(self) -> list[CornerBlendInfo]:
        """
        The blended corners in path order, with the deviation and largest curvature used (paths from waypoints / rounded_polygon; else empty).
        """
    @property
    def length(self) -> float:
        ...
    @property
    def num_segments(self) -> int:
        ...
    @property
    def orientation(self) -> Orientation:
        """
        The orientation law.
        """
    @property
    def seam_begin(self) -> float:
        """
        s at the start of the seam [m] (0 without leads)
        """
    @property
    def seam_end(self) -> float:
        """
        s at the end of the seam [m] (length without leads)
        """
    @property
    def waypoint_s(self) -> list[float]:
        """
        Arc length of each waypoint [m] (paths from waypoints / rounded_polygon; else empty).
        """
class PoseRow:
    """
    One tool pose of a pose file and its 1-based line.
    """
    @property
    def at(self) -> str:
        """
        where it is in the file, e.g. "rows[2], line 9 of seam.json"
        """
    @property
    def line(self) -> int:
        ...
    @property
    def pose(self) -> Pose:
        ...
class PoseTable:
    """
    The rows of a pose file (see parse_pose_csv).
    """
    @property
    def rotation(self) -> str:
        """
        "quaternion" or "rpy"
        """
    @property
    def rows(self) -> list[PoseRow]:
        ...
    @property
    def source(self) -> str:
        ...
class ProfileState:
    @property
    def phase(self) -> int:
        ...
    @property
    def s(self) -> float:
        ...
    @property
    def sd(self) -> float:
        ...
    @property
    def sdd(self) -> float:
        ...
    @property
    def sddd(self) -> float:
        ...
class Profile:
    """
    Eq. (6)-(8): 7-phase jerk-continuous path acceleration from x = [t_f, t_u, t_a].
    """
    @staticmethod
    def check(t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, s_e: typing.SupportsFloat | typing.SupportsIndex) -> str:
        """
        Empty string when valid, else the reason.
        """
    def __init__(self, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, s_e: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def at(self, t: typing.SupportsFloat | typing.SupportsIndex) -> ProfileState:
        ...
    def at_phase(self, phase: typing.SupportsInt | typing.SupportsIndex, t: typing.SupportsFloat | typing.SupportsIndex) -> ProfileState:
        ...
    def evaluate(self, t: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 4]"]:
        """
        (K,) times -> (K,4) [s, sd, sdd, sddd].
        """
    def phase_index(self, t: typing.SupportsFloat | typing.SupportsIndex) -> int:
        ...
    def time_at(self, s: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def s_e(self) -> float:
        ...
    @property
    def sd_max(self) -> float:
        ...
    @property
    def sdd_max(self) -> float:
        ...
    @property
    def switching_times(self) -> typing.Annotated[list[float], "FixedSize(8)"]:
        ...
    @property
    def t_a(self) -> float:
        ...
    @property
    def t_b(self) -> float:
        ...
    @property
    def t_f(self) -> float:
        ...
    @property
    def t_u(self) -> float:
        ...
    @property
    def uniform_length(self) -> float:
        """
        sd_max t_u [m]
        """
    @property
    def uniform_share(self) -> float:
        """
        uniform_length / s_e
        """
class IkOptions:
    """
    Options of the IK along the path (s-grid density, Newton tolerances).
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def branch(self) -> IkBranch:
        """
        IK branch without a seed: auto (best joint-limit margin), elbow_up, elbow_down, wrist_positive or wrist_negative (docs/robots.md)
        """
    @branch.setter
    def branch(self, arg0: IkBranch) -> None:
        ...
    @property
    def ds(self) -> float:
        """
        node spacing of the IK grid [m]
        """
    @ds.setter
    def ds(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ill_conditioned_tol(self) -> float:
        """
        flag nodes below this sigma_min (reported, not refused)
        """
    @ill_conditioned_tol.setter
    def ill_conditioned_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        """
        Newton iterations per node
        """
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_step(self) -> float:
        """
        largest Newton step [rad]
        """
    @max_step.setter
    def max_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_nodes_per_segment(self) -> int:
        """
        minimum IK intervals on a segment that curves or turns the tool (a steady line: >= 3)
        """
    @min_nodes_per_segment.setter
    def min_nodes_per_segment(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def redundancy(self) -> RedundancyObjective:
        """
        secondary objective of a redundant robot's self-motion
        """
    @redundancy.setter
    def redundancy(self, arg0: RedundancyObjective) -> None:
        ...
    @property
    def redundancy_gain(self) -> float:
        """
        gain k of z(q) [1/m]
        """
    @redundancy_gain.setter
    def redundancy_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_posture(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        [rad]; empty: the start configuration
        """
    @rest_posture.setter
    def rest_posture(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> None:
        ...
    @property
    def singular_tol(self) -> float:
        """
        refuse the path below this sigma_min
        """
    @singular_tol.setter
    def singular_tol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def task(self) -> IkTask:
        """
        what the tool follows: the whole pose (6-D) or the tool axis (position and tool z, 5-D)
        """
    @task.setter
    def task(self, arg0: IkTask) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        threads for the grid's derivatives and RNEA (0: all cores)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        """
        IK convergence [m + rad]: |dp| [m] + |dR| [rad]
        """
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BranchCandidate:
    """
    One IK branch at the path's start and how it fared.
    """
    @property
    def elbow_up(self) -> bool:
        ...
    @property
    def feasible(self) -> bool:
        """
        followed inside the joint limits
        """
    @property
    def joint(self) -> int:
        """
        joint of the failure (-1: not a joint limit)
        """
    @property
    def margin(self) -> float:
        """
        smallest distance to a position limit [rad]
        """
    @property
    def margin_joint(self) -> int:
        """
        its joint (0-based; -1: no limits)
        """
    @property
    def min_sigma(self) -> float:
        """
        smallest singular value of J along the path
        """
    @property
    def q_start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        the IK solution at s = 0 [rad]
        """
    @property
    def rejected(self) -> str:
        """
        why not chosen (empty: the chosen one)
        """
    @property
    def s(self) -> float:
        """
        where it failed [m]
        """
    @property
    def segment(self) -> int:
        ...
    @property
    def wrist_positive(self) -> bool:
        ...
class BranchChoice:
    """
    The automatic IK branch choice (no seed given).
    """
    @property
    def candidates(self) -> list[BranchCandidate]:
        ...
    @property
    def chosen(self) -> int:
        """
        index into candidates
        """
    @property
    def preference(self) -> IkBranch:
        ...
    @property
    def starts(self) -> int:
        """
        IK starts tried at s = 0
        """
class IkResult:
    @property
    def converged(self) -> bool:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def residual(self) -> float:
        ...
class JointPathDiagnostics:
    """
    Conditioning and reach of the IK grid.
    """
    def __getitem__(self, key: str) -> typing.Any:
        ...
    @property
    def ill_conditioned_nodes(self) -> int:
        """
        nodes with sigma_min < ik.ill_conditioned_tol
        """
    @property
    def max_iterations(self) -> int:
        """
        most Newton iterations of any node
        """
    @property
    def max_residual(self) -> float:
        """
        largest IK residual on the grid
        """
    @property
    def min_sigma(self) -> float:
        """
        smallest singular value of J on the grid
        """
    @property
    def min_sigma_s(self) -> float:
        """
        where [m]
        """
    @property
    def min_sigma_segment(self) -> int:
        ...
    @property
    def q_max(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) largest q of each joint along the path [rad]
        """
    @property
    def q_min(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) smallest q of each joint along the path [rad]
        """
class JointPathTable:
    """
    The IK grid as arrays (nodes, n), row-major.
    """
    @property
    def a(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M g'
        """
    @property
    def b(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M g'' + C(q, g') g'
        """
    @property
    def c(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        G(q) [N m]
        """
    @property
    def dddq(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g''' [rad/m^3], analytic at each node
        """
    @property
    def ddq(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g''(s) [rad/m^2]
        """
    @property
    def dq(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g'(s) [rad/m]
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g(s) [rad]
        """
    @property
    def residual(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (nodes,) IK residual
        """
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (nodes,) [m]
        """
    @property
    def segment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        """
        (nodes,) 0-based
        """
    @property
    def sigma_min(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (nodes,) smallest singular value of J
        """
class JointPath:
    """
    q = g(s) on the s-grid with g', g'' and the structured coefficients.
    """
    @property
    def a(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def b(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def c(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def dddq(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def ddq(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def diagnostics(self) -> JointPathDiagnostics:
        ...
    @property
    def dq(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def q(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def q_start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def residual(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def s(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def segment(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def sigma_min(self) -> typing.Any:
        """
        table.<name> (a view).
        """
    @property
    def table(self) -> typing.Any:
        """
        The grid as one JointPathTable (built once).
        """
class Binding:
    """
    The constraint closest to, or furthest beyond, its limit.
    """
    @property
    def joint(self) -> int:
        """
        0-based
        """
    @property
    def quantity(self) -> str:
        ...
    @property
    def ratio(self) -> float:
        """
        max |value| / limit
        """
    @property
    def s(self) -> float:
        ...
    @property
    def segment(self) -> int:
        ...
    @property
    def t(self) -> float:
        ...
class Evaluation:
    """
    Cost and constraints of one x; statistics are (Q,n): rows tau, qd, qdd (, qddd when Problem.quantities == 4, i.e. with a joint jerk limit).
    """
    @property
    def J(self) -> float:
        ...
    @property
    def J_e(self) -> float:
        ...
    @property
    def J_t(self) -> float:
        ...
    @property
    def at_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def at_segment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, n]"]:
        ...
    @property
    def at_t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def binding(self) -> Binding:
        ...
    @property
    def feasible(self) -> bool:
        ...
    @property
    def fitness(self) -> float:
        ...
    @property
    def h(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def ill_conditioned_nodes(self) -> int:
        """
        IK nodes with sigma_min < ik.ill_conditioned_tol
        """
    @property
    def max_abs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def min_sigma(self) -> float:
        """
        smallest singular value of J on the path
        """
    @property
    def min_sigma_s(self) -> float:
        """
        where [m]
        """
    @property
    def min_sigma_segment(self) -> int:
        ...
    @property
    def mode(self) -> str:
        ...
    @property
    def penalty(self) -> float:
        ...
    @property
    def ratio(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def samples(self) -> int:
        ...
    @property
    def sd_max(self) -> float:
        ...
    @property
    def sdd_max(self) -> float:
        ...
    @property
    def t_a(self) -> float:
        ...
    @property
    def t_b(self) -> float:
        ...
    @property
    def t_f(self) -> float:
        ...
    @property
    def t_u(self) -> float:
        ...
    @property
    def violation(self) -> float:
        ...
class Trajectory:
    """
    Sampled trajectory; arrays are samples x joints.
    """
    @property
    def path_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def qd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def qdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def qddd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint jerk (K, n) [rad/s^3], from the grid's g', g'', g'''
        """
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sddd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def segment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def tau(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def tool_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def tool_speed(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class Mode:
    """
    How the trajectory is computed from x: direct (IK and RNEA) or structured.
    
    Members:
    
      direct
    
      structured
    """
    __members__: typing.ClassVar[dict[str, Mode]]
    direct: typing.ClassVar[Mode]
    names: typing.ClassVar[tuple] = ('direct', 'structured')
    structured: typing.ClassVar[Mode]
    @typing.overload
    def __eq__(self, other: Mode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Mode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CruiseMode:
    """
    How structured mode evaluates the cruise phase.
    
    Members:
    
      closed_form
    
      sampled
    """
    __members__: typing.ClassVar[dict[str, CruiseMode]]
    closed_form: typing.ClassVar[CruiseMode]
    names: typing.ClassVar[tuple] = ('closed_form', 'sampled')
    sampled: typing.ClassVar[CruiseMode]
    @typing.overload
    def __eq__(self, other: CruiseMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CruiseMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ProblemOptions:
    """
    Cost weights and sampling of the evaluation.
    """
    ik: IkOptions
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def cruise(self) -> CruiseMode:
        """
        how the structured evaluation treats the cruise phase
        """
    @cruise.setter
    def cruise(self, arg0: CruiseMode) -> None:
        ...
    @property
    def samples(self) -> int:
        """
        quadrature intervals on [0, t_f]
        """
    @samples.setter
    def samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sigma(self) -> float:
        """
        penalty factor of eq. (11)
        """
    @sigma.setter
    def sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w1(self) -> float:
        """
        weight of J_t [1/s]
        """
    @w1.setter
    def w1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w2(self) -> float:
        """
        weight of J_e [1/(N^2 m^2 s)]
        """
    @w2.setter
    def w2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Problem:
    """
    Robot + path + options; the joint path is solved once.
    """
    @staticmethod
    def penalty(h: typing.Any, W: typing.Any, sigma: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        h, W (3n,), or (4n,) with a joint jerk limit; sigma >= 0.
        """
    def __init__(self, robot: RobotModel, path: Path, q_seed: typing.Any, options: ProblemOptions = ...) -> None:
        """
        Raises PathError when the path cannot be followed from the seed's branch; q_seed None: the branch is chosen automatically (ik_branch).
        """
    def evaluate(self, t_f: typing.Any, t_u: typing.Any, t_a: typing.Any, mode: typing.Any = 'structured', samples: typing.Any = 0, threads: typing.Any = 1) -> Evaluation:
        """
        Evaluate x = [t_f, t_u, t_a] [s]; samples > 0 overrides options.samples; threads: direct mode only (the result does not depend on it).
        """
    def sample(self, t_f: typing.Any, t_u: typing.Any, t_a: typing.Any, dt: typing.Any, mode: typing.Any = 'direct') -> Trajectory:
        """
        Trajectory on t_k = k dt (plus t_f).
        """
    def sample_quadrature(self, t_f: typing.Any, t_u: typing.Any, t_a: typing.Any, mode: typing.Any = 'structured', samples: typing.Any = 0) -> Trajectory:
        """
        Trajectory on the quadrature grid of evaluate() (one-sided duplicates at segment boundaries).
        """
    @property
    def ik_branch(self) -> typing.Any:
        """
        The automatic IK branch choice (BranchChoice), or None when a seed was given.
        """
    @property
    def joint_path(self) -> JointPath:
        ...
    @property
    def limits(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (Q n,) tau_max, qd_max, qdd_max (, jerk_max)
        """
    @property
    def options(self) -> ProblemOptions:
        """
        A copy of the options (read-only: changing it changes nothing).
        """
    @property
    def path(self) -> Path:
        ...
    @property
    def path_length(self) -> float:
        ...
    @property
    def quantities(self) -> int:
        """
        Q: 3 (tau, qd, qdd), or 4 (also qddd) when some joint has a finite jerk_max
        """
    @property
    def robot(self) -> RobotModel:
        ...
class TrajectorySampler:
    """
    Problem.sample() a block at a time: the same rows, bit for bit.
    """
    def __init__(self, problem: Problem, t_f: typing.Any, t_u: typing.Any, t_a: typing.Any, dt: typing.Any, mode: typing.Any = 'direct') -> None:
        ...
    def next(self, count: typing.SupportsInt | typing.SupportsIndex) -> Trajectory:
        """
        The next min(count, samples - done) samples as a Trajectory.
        """
    @property
    def done(self) -> int:
        """
        samples returned so far
        """
    @property
    def samples(self) -> int:
        """
        samples of the whole trajectory
        """
class UniformMode:
    """
    What the uniform-speed section covers.
    
    Members:
    
      shares
    
      seam
    """
    __members__: typing.ClassVar[dict[str, UniformMode]]
    names: typing.ClassVar[tuple] = ('shares', 'seam')
    seam: typing.ClassVar[UniformMode]
    shares: typing.ClassVar[UniformMode]
    @typing.overload
    def __eq__(self, other: UniformMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: UniformMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class TimingBox:
    """
    The PSO's search box of x = [t_f, t_u, t_a] and its modes (unset: free).
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    def validate(self) -> None:
        """
        Raise InputError (.field: the TimingBox field) unless this box is valid.
        """
    @property
    def alpha1(self) -> float:
        """
        t_u > alpha1 t_f
        """
    @alpha1.setter
    def alpha1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def alpha2(self) -> float:
        """
        t_u < alpha2 t_f
        """
    @alpha2.setter
    def alpha2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_speed(self) -> float | None:
        """
        required cruise (uniform-section) tool speed [m/s]; 0: free (chosen by the optimiser)
        """
    @cruise_speed.setter
    def cruise_speed(self, arg1: typing.Any) -> None:
        ...
    @property
    def seam_lead(self) -> float:
        """
        mode seam: the shorter lead [m] (optimize() sets it from the path)
        """
    @seam_lead.setter
    def seam_lead(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def t_a_margin(self) -> float:
        """
        keeps t_b > 0
        """
    @t_a_margin.setter
    def t_a_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def t_b_min(self) -> float:
        """
        shortest transition t_b [s] (0: the paper's box)
        """
    @t_b_min.setter
    def t_b_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def t_max(self) -> float:
        """
        largest motion time [s]
        """
    @t_max.setter
    def t_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def t_min(self) -> float:
        """
        smallest motion time [s]
        """
    @t_min.setter
    def t_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def total_time(self) -> float | None:
        """
        fixed total time t_f [s]; 0: free (the search runs over t_u, t_a only when set)
        """
    @total_time.setter
    def total_time(self, arg1: typing.Any) -> None:
        ...
    @property
    def uniform(self) -> UniformMode:
        """
        what the uniform section covers: shares or seam
        """
    @uniform.setter
    def uniform(self, arg0: UniformMode) -> None:
        ...
class BoundHandling:
    """
    What happens to a particle that leaves the box.
    
    Members:
    
      clamp
    
      reflect
    
      fraction
    """
    __members__: typing.ClassVar[dict[str, BoundHandling]]
    clamp: typing.ClassVar[BoundHandling]
    fraction: typing.ClassVar[BoundHandling]
    names: typing.ClassVar[tuple] = ('clamp', 'reflect', 'fraction')
    reflect: typing.ClassVar[BoundHandling]
    @typing.overload
    def __eq__(self, other: BoundHandling) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: BoundHandling) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ConstraintHandling:
    """
    How limits enter the comparison of particles.
    
    Members:
    
      paper
    
      feasibility_first
    """
    __members__: typing.ClassVar[dict[str, ConstraintHandling]]
    feasibility_first: typing.ClassVar[ConstraintHandling]
    names: typing.ClassVar[tuple] = ('paper', 'feasibility_first')
    paper: typing.ClassVar[ConstraintHandling]
    @typing.overload
    def __eq__(self, other: ConstraintHandling) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    @typing.overload
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __init__(self, name: str) -> None:
        """
        The value named `name` (one of `names`).
        """
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ConstraintHandling) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @typing.overload
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PsoOptions:
    """
    The swarm's settings; defaults from the paper's Table III.
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    def validate(self) -> None:
        """
        Raise InputError (.field: the PsoOptions field) unless these options are valid.
        """
    @property
    def bounds(self) -> BoundHandling:
        """
        bound handling
        """
    @bounds.setter
    def bounds(self, arg0: BoundHandling) -> None:
        ...
    @property
    def c1(self) -> float:
        """
        individual factor
        """
    @c1.setter
    def c1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def c2(self) -> float:
        """
        social factor
        """
    @c2.setter
    def c2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def constraints(self) -> ConstraintHandling:
        """
        constraint handling
        """
    @constraints.setter
    def constraints(self, arg0: ConstraintHandling) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        velocity inertia w
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def iterations(self) -> int:
        """
        iterations N
        """
    @iterations.setter
    def iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def pseudo_time(self) -> float:
        """
        pseudo time interval p_t
        """
    @pseudo_time.setter
    def pseudo_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        random seed
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sigma(self) -> float | None:
        """
        penalty factor of eq. (11) used by the swarm (None: the problem's, cost.sigma)
        """
    @sigma.setter
    def sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def swarm_size(self) -> int:
        """
        particles m
        """
    @swarm_size.setter
    def swarm_size(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        worker threads (0: all cores)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class PlanOptions:
    """
    The settings of optimize(): swarm, box, margin, verification.
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    def validate(self) -> None:
        """
        Raise InputError (.field: PsoOptions, TimingBox or PlanOptions field) unless these options are valid; optimize() checks them again.
        """
    @property
    def box(self) -> TimingBox:
        """
        the search box and its modes
        """
    @box.setter
    def box(self, arg0: TimingBox) -> None:
        ...
    @property
    def limit_margin(self) -> float:
        """
        the swarm plans against limits x (1 - limit_margin)
        """
    @limit_margin.setter
    def limit_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def swarm(self) -> PsoOptions:
        """
        the swarm
        """
    @swarm.setter
    def swarm(self, arg0: PsoOptions) -> None:
        ...
    @property
    def verify_factor(self) -> int:
        """
        the best x is verified in direct mode on verify_factor x cost.samples intervals
        """
    @verify_factor.setter
    def verify_factor(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class PsoResult:
    """
    One PSO run; iteration 0 is the initial swarm.
    """
    @property
    def J(self) -> float:
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def feasible(self) -> bool:
        ...
    @property
    def fitness(self) -> float:
        ...
    @property
    def history(self) -> list[float]:
        """
        global-best fitness per iteration (N+1,)
        """
    @property
    def history_violation(self) -> list[float]:
        ...
    @property
    def history_x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (N+1, 3)
        """
    @property
    def penalty(self) -> float:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def threads(self) -> int:
        ...
    @property
    def violation(self) -> float:
        ...
    @property
    def x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        [t_f, t_u, t_a] [s]
        """
class PlanResult:
    """
    PSO result, structured evaluation of the best x, dense direct verification.
    """
    @property
    def best(self) -> Evaluation:
        ...
    @property
    def feasible(self) -> bool:
        """
        pso.feasible and verification.feasible
        """
    @property
    def pso(self) -> PsoResult:
        ...
    @property
    def verification(self) -> Evaluation:
        ...
class ActiveBound:
    """
    A bound of the search box that x sits on (key '' if none).
    """
    @property
    def bound(self) -> str:
        """
        e.g. 't_u = alpha2 t_f'
        """
    @property
    def key(self) -> str:
        """
        the configuration key that moves it, e.g. 'pso.alpha2'
        """
    @property
    def value(self) -> float:
        """
        the bound's value [s]
        """
class FeasibleLimits:
    """
    What would plan feasibly on the same path and limits.
    """
    @property
    def cruise_speed(self) -> float:
        """
        fastest feasible cruise speed [m/s] (0: none)
        """
    @property
    def plans(self) -> int:
        """
        optimize() runs spent
        """
    @property
    def speed_t_max(self) -> float:
        """
        the t_max [s] the speed was planned with
        """
    @property
    def time_t_max(self) -> float:
        """
        the t_max [s] the time was planned with
        """
    @property
    def total_time(self) -> float:
        """
        shortest feasible total time [s] (0: none)
        """
class SeamWindow:
    """
    Where the profile of x puts the seam of the path.
    """
    @property
    def lead_in(self) -> float:
        """
        lead-in length used by the acceleration ramp [m]
        """
    @property
    def lead_out(self) -> float:
        """
        lead-out length used by the deceleration ramp [m]
        """
    @property
    def ramp(self) -> float:
        """
        length of each ramp [m]
        """
    @property
    def s_begin(self) -> float:
        """
        s at the seam's start [m]
        """
    @property
    def s_end(self) -> float:
        """
        s at the seam's end [m]
        """
    @property
    def share(self) -> float:
        """
        share of the seam's length at the cruise speed
        """
    @property
    def speed(self) -> float:
        """
        cruise speed [m/s]
        """
    @property
    def t_off(self) -> float:
        """
        t at the seam's end [s] (process off)
        """
    @property
    def t_on(self) -> float:
        """
        t at the seam's start [s] (process on)
        """
class PathCoefficients:
    """
    Structured coefficients at given s; arrays (points, n): q, dq, ddq, a, b, c.
    """
    @property
    def a(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M g' (K,n)
        """
    @property
    def b(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        M g'' + C(q, g') g' (K,n)
        """
    @property
    def c(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        G(q) (K,n) [N m]
        """
    @property
    def ddq(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g''(s) (K,n) [rad/m^2]
        """
    @property
    def dq(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g'(s) (K,n) [rad/m]
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        g(s) (K,n) [rad]
        """
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (K,) [m]
        """
    @property
    def segment(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        """
        (K,) 0-based
        """
class TimingEvaluation:
    """
    Cost and limits of a timing on an s-grid; statistics (3,n): rows tau, qd, qdd.
    """
    @property
    def J(self) -> float:
        ...
    @property
    def J_e(self) -> float:
        ...
    @property
    def J_t(self) -> float:
        ...
    @property
    def at_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, n]"]:
        ...
    @property
    def at_t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, n]"]:
        ...
    @property
    def binding(self) -> Binding:
        ...
    @property
    def feasible(self) -> bool:
        ...
    @property
    def h(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def max_abs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, n]"]:
        ...
    @property
    def overflow(self) -> str:
        """
        why J is +inf when the timing overflowed (the first sample whose torques are not finite); '' otherwise
        """
    @property
    def ratio(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, n]"]:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N+1,) [m]
        """
    @property
    def samples(self) -> int:
        ...
    @property
    def sd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N+1,) [m/s]
        """
    @property
    def sd_max(self) -> float:
        ...
    @property
    def sdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N,) constant per interval [m/s^2]
        """
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N+1,) time at the gridpoints [s]
        """
    @property
    def t_f(self) -> float:
        ...
    @property
    def violation(self) -> float:
        ...
class ToppFriction:
    """
    How viscous friction enters the torque rows of canonical_rows().
    
    Members:
    
      bound : bounded conservatively by linear functions of x = sd^2
    
      ignore : left out
    """
    __members__: typing.ClassVar[dict[str, ToppFriction]]
    bound: typing.ClassVar[ToppFriction]
    ignore: typing.ClassVar[ToppFriction]
    @typing.overload
    def __eq__(self, other: ToppFriction) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ToppFriction) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ToppRows:
    """
    TOPP-RA's canonical linear constraints (a u + b x + c) <= 1 per gridpoint, u = sdd, x = sd^2, normalised by the limits.
    """
    @property
    def a(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (N+1, 1 + 12 n) coefficient of u [s^2/m]
        """
    @property
    def b(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (N+1, 1 + 12 n) coefficient of x [s^2/m^2]
        """
    @property
    def c(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (N+1, 1 + 12 n) constant term (dimensionless)
        """
    @property
    def x_speed(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N+1,) joint-speed bound on x at the gridpoints [m^2/s^2]
        """
class BoundOptions:
    """
    What the lower bound of bound_problem() covers.
    """
    def __init__(self, *args, **kwargs) -> None:
        """
        Keywords: any of the fields; the others keep their defaults.
        """
    def __setattr__(self, name: str, value: typing.Any) -> None:
        ...
    @property
    def certified(self) -> bool:
        """
        the certified relaxation (False: the Verscheure discretisation, converging from above)
        """
    @certified.setter
    def certified(self, arg0: bool) -> None:
        ...
    @property
    def cruise_speed(self) -> float:
        """
        fixed cruise speed [m/s] (0: free)
        """
    @cruise_speed.setter
    def cruise_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> bool:
        """
        viscous friction by the relaxation (False: none)
        """
    @friction.setter
    def friction(self, arg0: bool) -> None:
        ...
    @property
    def intervals(self) -> int:
        """
        bound_grid(): uniform intervals of the discretisation's grid (2 ... 100000)
        """
    @intervals.setter
    def intervals(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def refine(self) -> int:
        """
        bound_grid(): intervals per IK cell of the certified grid (1 ... 64)
        """
    @refine.setter
    def refine(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def total_time(self) -> float:
        """
        t_f <= total_time [s] (0: free)
        """
    @total_time.setter
    def total_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def uniform_begin(self) -> float:
        """
        start of the uniform section [m]
        """
    @uniform_begin.setter
    def uniform_begin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def uniform_end(self) -> float:
        """
        end of the uniform section [m] (= begin: none)
        """
    @uniform_end.setter
    def uniform_end(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BoundProblem:
    """
    The bound's SOCP min q^T z + q0 s.t. A z + s = h, s in K (Clarabel's form).
    """
    @property
    def A_col(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def A_row(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def A_val(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def b_index(self) -> int:
        """
        b_k = sd^2 at z[b_index + k]
        """
    @property
    def c_index(self) -> int:
        """
        c_k <= sqrt(b_k) at z[c_index + k]
        """
    @property
    def cols(self) -> int:
        ...
    @property
    def energy0(self) -> float:
        ...
    @property
    def h(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def nonnegative(self) -> int:
        """
        rows of the nonnegative cone (next)
        """
    @property
    def q_energy(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        J_e = q_energy^T z + energy0
        """
    @property
    def q_time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        J_t = q_time^T z
        """
    @property
    def rows(self) -> int:
        ...
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (N+1,) gridpoints [m]
        """
    @property
    def soc(self) -> list[int]:
        """
        sizes of the second-order cones (then, in order)
        """
    @property
    def zero(self) -> int:
        """
        rows of the zero cone (first)
        """
def active_box_bound(problem: Problem, options: PlanOptions, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> ActiveBound:
    """
    The box bound x sits on within rtol (ActiveBound; key '' when none).
    """
def always_cruising(box: TimingBox, path_length: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[list[float], "FixedSize(2)"]:
    """
    [d, s_e - d] [m]: the part of the path every x in the box keeps in its uniform section.
    """
def blend_line_arc_junctions(segments: collections.abc.Sequence[Segment], length: typing.SupportsFloat | typing.SupportsIndex) -> tuple[list[Segment], list[JunctionBlendInfo]]:
    """
    (segments, infos): every tangent line/arc junction with a curvature jump replaced by two clothoids (curvature-continuous) that leave the line `length` [m] before it.
    """
@typing.overload
def blend_waypoints(points: typing.Any, radii: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], closed: bool = False, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[Segment]:
    """
    Lines and corner blends of a polyline (k,3) [m]; radii [m]: one per corner (k-2 open, k closed), 0 allowed at straight corners; corner_blend 'arc' (tangent arcs) or 'g2' (clothoid pairs); corner_tolerance > 0 [m]: every blend deviates this much from its corner (radii unused).
    """
@typing.overload
def blend_waypoints(points: typing.Any, radius: typing.SupportsFloat | typing.SupportsIndex, closed: bool = False, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> list[Segment]:
    """
    The same with one blend radius [m] for every corner.
    """
def bound_grid(problem: Problem, options: BoundOptions = ...) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The bound's gridpoints [m] for options: the IK nodes refined (certified) or uniform intervals plus the segment boundaries, with the uniform section's ends.
    """
def bound_problem(problem: Problem, grid: typing.Any, options: BoundOptions = ...) -> BoundProblem:
    """
    The lower bound's SOCP on the gridpoints grid (N+1,) [m] (cpp/include/tetraj/bound.hpp).
    """
@typing.overload
def box_violation(box: TimingBox, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, path_length: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> str:
    """
    Why x = [t_f, t_u, t_a] [s] is outside the PSO search box (naming the bound), or '' when inside (each bound relaxed by rtol relative).
    """
@typing.overload
def box_violation(options: PlanOptions, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, path_length: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> str:
    """
    The same for options.box, after checking all the options.
    """
@typing.overload
def box_violation(problem: Problem, options: PlanOptions, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex, rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-09) -> str:
    """
    The same for the box optimize() searches on problem (its seam's lead).
    """
def branch_seeds(robot: RobotModel) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    """
    The multi-start seeds of the automatic IK branch (docs/robots.md).
    """
def canonical_rows(problem: Problem, grid: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], limit_margin: typing.SupportsFloat | typing.SupportsIndex, friction: ToppFriction = ..., x_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] = []) -> ToppRows:
    """
    TOPP-RA's constraint rows for problem on the gridpoints grid (N+1,) [m] (0 ... s_e, increasing), limits tightened by the relative limit_margin in [0, 1). Columns: the joint-speed row in the middle of each interval, then for the near end, middle and far end of each interval: qdd <= qdd_max, -qdd <= qdd_max, tau <= tau_max, -tau <= tau_max (n columns each). friction=bound bounds mu g' sd by its tangent at the reference x_ref (N+1,) [m^2/s^2] (empty: the speed bound) and its chord on [0, x_speed].
    """
def check_topp_gridpoints(count: typing.Any, field: str = 'canonical_rows.grid') -> None:
    """
    InputError (naming field) unless 3 <= count <= MAX_TOPP_GRIDPOINTS.
    """
def cruise_speed_cap(problem: Problem, s_a: typing.SupportsFloat | typing.SupportsIndex, s_b: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The fastest cruise speed [m/s] the cruise alone admits at the grid nodes of [s_a, s_b] (closed form: qd = g' v, qdd = g'' v^2, qddd = g''' v^3, tau = b v^2 + mu g' v + c); 0: none, inf: unlimited.
    """
@typing.overload
def cruise_speed_range(box: TimingBox, path_length: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[list[float], "FixedSize(2)"]:
    """
    (v_min, v_max) [m/s]: the cruise speeds the box allows on a path of length s_e [m].
    """
@typing.overload
def cruise_speed_range(options: PlanOptions, path_length: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[list[float], "FixedSize(2)"]:
    """
    The same for options.box, after checking all the options.
    """
def csv_text(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], digits: typing.SupportsInt | typing.SupportsIndex = 12) -> bytes:
    """
    CSV text (bytes) of a (K, C) array, every value as "%.<digits>g".
    """
def default_t_max(box: TimingBox, path_length: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The default of t_max [s] for this box's mode on a path of length s_e [m]: 20 s, raised to total_time and to the largest t_f of the required cruise speed.
    """
def evaluate_timing(problem: Problem, s: typing.Any, sd: typing.Any, substeps: typing.Any = 8) -> TimingEvaluation:
    """
    Cost and limits of the timing with path speed sd (N+1,) [m/s] at gridpoints s (N+1,) [m] (0 .. s_e) and constant path acceleration in between (TOPP-RA's form); substeps Simpson steps per interval.
    """
def feasible_limits(problem: Problem, options: PlanOptions, rel_tol: typing.SupportsFloat | typing.SupportsIndex = 0.001) -> FeasibleLimits:
    """
    The fastest feasible cruise speed and the shortest feasible total time, by bisection with optimize().
    """
def joint_derivatives(solver: RobotSolver, q: typing.Any, sample: PathSample) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], float]:
    """
    (g'(s) (n,) [rad/m], g''(s) (n,) [rad/m^2], smallest singular value of J).
    """
def joint_third_derivative(solver: RobotSolver, q: typing.Any, sample: PathSample) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    g'''(s) (n,) [rad/m^3], analytic (the velocity-level relation differentiated twice).
    """
def optimize(problem: Problem, options: PlanOptions = ..., progress: typing.Any = None) -> PlanResult:
    """
    Optimise x = [t_f, t_u, t_a] with the parallel PSO (GIL released), then verify the best x in direct mode on a grid options.verify_factor x denser. progress(iteration, iterations, best_fitness) may return False to stop.
    """
def parse_pose_csv(text: str, source: str = 'the pose text', length_unit: str = '', angle_unit: str = '') -> PoseTable:
    """
    CSV text of tool poses (header x, y, z and qw, qx, qy, qz or roll, pitch, yaw; m and rad unless '# units: length = mm, angle = deg' or length_unit / angle_unit say otherwise).
    """
def parse_pose_json(text: str, source: str = 'the pose text', length_unit: str = '', angle_unit: str = '') -> PoseTable:
    """
    JSON text of tool poses: {"units": {"length": "m"|"mm", "angle": "rad"|"deg"}, "columns": [...], "rows": [[...], ...]}, or rows as objects (a list, or under "rows").
    """
def path_coefficients(problem: Problem, s: typing.Any, side: typing.Any = 'right') -> PathCoefficients:
    """
    Coefficients at s (K,) [m] in [0, s_e]; at a segment boundary side 'left' uses the segment before it.
    """
def path_from_poses(table: PoseTable, blend_radius: typing.SupportsFloat | typing.SupportsIndex = 0.0, corner_blend: str = 'arc', corner_tolerance: typing.SupportsFloat | typing.SupportsIndex = 0.0, join_collinear: bool = False) -> Path:
    """
    Lines through the rows with corner blends ('arc' or 'g2') of blend_radius [m], or of deviation corner_tolerance [m] from each row (then blend_radius 0: a radius or a tolerance), the orientation interpolated between the rows (keyed at waypoint_s); join_collinear: runs of collinear rows of one orientation as one line.
    """
def read_pose_csv(path: str, length_unit: str = '', angle_unit: str = '') -> PoseTable:
    """
    parse_pose_csv() of a file.
    """
def read_pose_file(path: str, length_unit: str = '', angle_unit: str = '') -> PoseTable:
    """
    A pose file by its extension: parse_pose_json() for .json, parse_pose_csv() otherwise; length_unit 'm' | 'mm' and angle_unit 'rad' | 'deg' ('': as the file declares, else m and rad).
    """
def robot_from_urdf_file(path: str, options: UrdfOptions) -> UrdfChain:
    """
    Read the chain options.base_link -> options.tip_link of a URDF file (urdfdom). Raises ValueError naming the file, link or joint.
    """
def robot_from_urdf_string(xml: str, options: UrdfOptions) -> UrdfChain:
    """
    Same as robot_from_urdf_file, from the URDF's XML text.
    """
def rot_x(angle: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation matrix about x by angle [rad], (3,3).
    """
def rot_y(angle: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation matrix about y by angle [rad], (3,3).
    """
def rot_z(angle: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation matrix about z by angle [rad], (3,3).
    """
def rpy(roll: typing.SupportsFloat | typing.SupportsIndex, pitch: typing.SupportsFloat | typing.SupportsIndex, yaw: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation Rz(yaw) Ry(pitch) Rx(roll) [rad], (3,3).
    """
def rpy_angles(R: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    [roll, pitch, yaw] [rad] of a rotation R = rpy(roll, pitch, yaw) (pitch in [-pi/2, pi/2]).
    """
def seam_lead(path: Path) -> float:
    """
    The shorter lead of a path [m] (0 without leads).
    """
def seam_window(problem: Problem, t_f: typing.SupportsFloat | typing.SupportsIndex, t_u: typing.SupportsFloat | typing.SupportsIndex, t_a: typing.SupportsFloat | typing.SupportsIndex) -> SeamWindow:
    """
    The seam window of x on the problem's path.
    """
def solve_ik(solver: RobotSolver, target: Pose, seed: typing.Any, options: IkOptions = ...) -> IkResult:
    """
    Full-pose IK (6 joints) by damped Newton on KDL FK + Jacobian from seed (n,).
    """
def tangent_continuity(segments: collections.abc.Sequence[Segment]) -> list[SegmentJoint]:
    """
    One SegmentJoint per consecutive pair (len(segments) - 1); Path refuses gap > PATH_MAX_GAP [m] or angle > PATH_MAX_TURN [rad].
    """
def trajectory_samples(t_f: typing.Any, dt: typing.Any, field: str = 'sample.dt', limit: typing.SupportsInt | typing.SupportsIndex = 2000000) -> float:
    """
    Samples of a trajectory over [0, t_f] [s] every dt [s]; InputError (naming field) beyond the bound.
    """
def uniform_shares(box: TimingBox, path_length: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[list[float], "FixedSize(2)"]:
    """
    (lower, upper) shares of t_f that bound t_u: (alpha1, alpha2), or the seam's in mode seam.
    """
def verification_samples(problem: Problem, factor: typing.Any, field: str = 'PlanOptions.verify_factor') -> int:
    """
    Intervals of the dense verification: factor x problem.options.samples, checked (InputError naming field).
    """
MAX_EXPORT_SAMPLES: int = 20000000
MAX_TOPP_GRIDPOINTS: int = 100000
MAX_TRAJECTORY_SAMPLES: int = 2000000
MAX_VERIFY_FACTOR: int = 100
PATH_MAX_GAP: float = 1e-09
PATH_MAX_TURN: float = 1e-06
__version__: str = '0.1.0'
