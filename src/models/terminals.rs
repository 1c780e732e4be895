//! The terminals the plant and the controller have in common, declared once so that both
//! models carry the same name, kind, matching rule and member names: a tool that connects
//! terminals by name (or kind) and `plug` matching wires the closed loop of ClosedLoop.ssp,
//! the plant's `joint_state` outputs to the controller's `joint_state` inputs and the
//! controller's `actuator_force` outputs to the plant's `actuator_force` inputs.

use crate::fmi::terminals::{MatchingRule, Terminal, signal};

/// θ, φ, θ̇, φ̇: the plant's outputs, the controller's measurement inputs.
pub const JOINT_STATE: Terminal = Terminal {
    name: "joint_state",
    kind: "_crf_JointState",
    matching_rule: MatchingRule::Plug,
    description: "Joint state q = (theta, phi) and its rate (rad, rad/s)",
    members: &[
        signal("theta"),
        signal("phi"),
        signal("theta_dot"),
        signal("phi_dot"),
    ],
    color: [0, 114, 178],
};

/// u_F1, u_F2: the controller's outputs, the plant's inputs.
pub const ACTUATOR_FORCE: Terminal = Terminal {
    name: "actuator_force",
    kind: "_crf_ActuatorForce",
    matching_rule: MatchingRule::Plug,
    description: "Commanded force-equivalent actuator forces u_F (N)",
    members: &[signal("u_F1"), signal("u_F2")],
    color: [213, 94, 0],
};
