<!-- A cart-pole for lingo's C example: a 1 kg cart on a rail with a 1 m,
     0.1 kg pole on a hinge, pushed by a motor of at most 20 N. Written for
     this example; the proportions are the classic ones (Barto, Sutton and
     Anderson 1983: pole half-length 0.5 m, pole mass 0.1 kg, cart 1 kg). -->
<mujoco model="cartpole">
  <option timestep="0.002" integrator="implicitfast"/>
  <worldbody>
    <geom name="rail" type="box" size="3 0.02 0.02" pos="0 0 0" contype="0" conaffinity="0"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" range="-2.5 2.5" limited="true" damping="0.1"/>
      <geom name="cart" type="box" size="0.15 0.1 0.05" mass="1" contype="0" conaffinity="0"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" damping="0.005"/>
        <geom name="pole" type="capsule" fromto="0 0 0 0 0 1" size="0.02" mass="0.1" contype="0" conaffinity="0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="push" joint="slider" gear="1" ctrlrange="-20 20" ctrllimited="true"/>
  </actuator>
</mujoco>
