use std::hint::black_box;
include!("/tmp/prog.txt");
fn main() {
    let schema = lingo::envs::schema("panda-pick-and-place").unwrap();
    let mut c = lingo::runtime::Controller::compile(PROGRAM, &schema).unwrap();
    let mut states = Vec::new();
    for k in 0..16 {
        let mut i = c.inputs();
        let s = k as f64 * 0.013;
        i.set("gripper_position", &[0.02 + s, -0.01, 0.1 - s * 0.5]).unwrap();
        i.set("gripper_speed", &[0.0, 0.01 * s, 0.0]).unwrap();
        i.set_scalar("gripper_finger_distance", if k % 3 == 0 { 0.03 } else { 0.07 }).unwrap();
        i.set("object_position", &[0.02 + s * (k % 2) as f64, -0.01 + 0.001 * k as f64, 0.02]).unwrap();
        i.set("target_position", &[0.1, 0.1 - s, 0.15]).unwrap();
        states.push(i.as_slice().to_vec());
    }
    let mut out = [0.0; 4];
    for i in 0..30_000_000usize {
        c.act_flat(black_box(&states[i % 16]), &mut out).unwrap();
        black_box(&out);
    }
}
