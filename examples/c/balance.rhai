// Keep the pole upright and bring the cart back to the middle: a linear
// state feedback. The gains come from a grid search on cartpole.xml; the
// pole-angle term dominates because a 1 m pole falls in about a second.
fn controller(cart_position, cart_velocity, pole_angle, pole_angular_velocity) {
    let force = 1.0 * cart_position + 2.0 * cart_velocity
        + 30.0 * pole_angle + 5.0 * pole_angular_velocity;
    clip(force, -20.0, 20.0)
}
