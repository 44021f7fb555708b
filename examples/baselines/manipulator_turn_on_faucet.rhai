// Code-as-Policies baseline for "Turn on the faucet": the valve's lever
// turns clockwise seen from above (about −z) through 90°, its tip going
// from −x of the valve round to +y; the hand, just above the lever, sweeps
// a quarter circle about the valve's axis and takes the lever with it.
let tip = get_object_position("faucet_handle");
let h = tip.z + 0.06;
end_effector_to([tip.x, tip.y + 0.06, h]);
end_effector_to([tip.x, tip.y + 0.03, tip.z + 0.03]);
for k in 1..7 {
    // The lever (0.09 m) pivots about the valve, 0.09 m along +x from its tip.
    let a = k * 0.2618;
    let x = tip.x + 0.09 - 0.09 * cos(a);
    let y = tip.y + 0.03 + 0.09 * sin(a);
    end_effector_to([x, y, tip.z + 0.03]);
}
