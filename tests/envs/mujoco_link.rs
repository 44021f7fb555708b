//! MuJoCo is linked and runs: a sphere falls freely for 10,000 steps.

use mujoco_rs::prelude::*;

#[test]
fn a_free_falling_sphere_follows_gravity() {
    let model = MjModel::from_xml_string(
        r#"<mujoco><option timestep="0.001" gravity="0 0 -9.81" integrator="RK4"/>
        <worldbody><body name="ball" pos="0 0 100"><freejoint/>
        <geom type="sphere" size="0.1" mass="1"/></body></worldbody></mujoco>"#,
    )
    .unwrap();
    let mut data = MjData::new(&model);
    for _ in 0..10_000 {
        data.step();
    }
    let t = 10_000.0 * 0.001;
    let z = data.qpos()[2];
    let expected = 100.0 - 0.5 * 9.81 * t * t;
    assert!((z - expected).abs() < 1e-3, "z {z} vs {expected}");
}
