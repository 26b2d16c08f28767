<mujoco model="kambara">
  <!--
    Kambara AUV (Australian National University), as modelled in "Finite-Time Output Feedback
    Tracking Control for Autonomous Underwater Vehicles", Sec. V: one free rigid body plus the
    hydrodynamic parameters that MJCF cannot express, for the ftauv toolkit.

    FRAMES (the one mapping between the paper and MuJoCo; see src/frames.rs)
      Paper: inertial frame NED (x north, y east, z DOWN); body frame x forward, y right, z down.
      MuJoCo world: z UP, gravity along -z. This file's body frame: x forward, y LEFT, z UP.
      Both pairs are related by T = diag(1, -1, -1), a rotation by pi about x:
        r_mujoco = T r_ned;   b_body_here = T b_body_paper (velocities, forces, moments, points);
        q_mujoco = [eta, eps1, -eps2, -eps3] for the paper's q = [eta, eps].
      So a paper depth z_ned = -5 m is z = +5 m here, and the paper's centre of buoyancy
      r_B = [-0.017, 0, -0.115] m (above the CG) is the site "kambara/cob" at [-0.017, 0, +0.115].

    PARAMETERS (paper Sec. V, nominal; the controller uses these, the simulated vehicle scales them
    by the scenario's uncertainty)
      Native MJCF, exact:
        rigid-body mass m = W / g = 1148 N / 9.81 m/s^2 = 117.02344546381244 kg (gravity below);
        rigid-body inertia I_B = M2 = diag(14.08, 12.98, 16.07) kg m^2 at the CG (body origin): the
          whole rotational inertia of (20) is carried by the rigid body, so MuJoCo's gyroscopic term
          (I w) x w is exactly the paper's C2(w) w;
        centre of gravity r_G = 0 (inertial pos); centre of buoyancy r_B: site "kambara/cob".
      Custom numerics (applied by ftauv's Rust hydrodynamics plugin, src/hydro.rs):
        kambara/added_mass         diag(M_A) = [M1 - m I, M2 - I_B]:
                                   M1 = diag(175.4, 140.8, 140.8) kg  ->  [58.377, 23.777, 23.777, 0, 0, 0]
        kambara/damping_linear     [d_v1 d_v2 d_v3 d_w1 d_w2 d_w3]   (N s/m, N m s)
        kambara/damping_quadratic  [d_Q1 ... d_Q6]                    (N s^2/m^2, N m s^2)
        kambara/buoyancy           B = rho g V (N)
      Diagonal matrices are the same in the paper's and in this body frame.

    MuJoCo's own fluid forces are off (density = viscosity = 0) so that nothing is counted twice;
    MuJoCo 2.2.2 has no buoyancy, which is why the plugin applies it. Contacts are disabled on every
    geom (no floor: the vehicle is submerged). The geoms are visual only: the explicit <inertial>
    element defines the mass properties.

    ACTUATION
      The paper's control tau = [tau1; tau2] is a body-frame generalized force at the CG, not a set
      of thrusters: the plugin applies it there (site "kambara/thrust" marks the point), with the
      scenario's saturation applied by the controller. (Six MJCF site motors would do the same at
      about 4 us per RK4 step, measured, for no added fidelity.)

    Open it in MuJoCo's viewer:  mujoco-simulate models/kambara.xml   (Debian libmujoco-samples)
  -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81" density="0" viscosity="0"/>

  <custom>
    <numeric name="kambara/added_mass" data="58.37655453618757 23.776554536187575 23.776554536187575 0 0 0"/>
    <numeric name="kambara/damping_linear" data="120 90 150 15 15 18"/>
    <numeric name="kambara/damping_quadratic" data="90 90 120 10 12 15"/>
    <numeric name="kambara/buoyancy" data="1108"/>
  </custom>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <headlight ambient="0.35 0.35 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture name="sea" type="skybox" builtin="gradient" rgb1="0.10 0.35 0.55" rgb2="0.01 0.05 0.12" width="256" height="256"/>
    <material name="hull" rgba="0.95 0.75 0.10 1"/>
    <material name="frame" rgba="0.70 0.72 0.75 1"/>
    <material name="thruster" rgba="0.15 0.15 0.18 1"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" group="1"/>
    <site group="3"/>
  </default>

  <worldbody>
    <light name="sun" pos="0 0 30" dir="0 0 -1" diffuse="0.6 0.6 0.6"/>
    <body name="kambara" pos="0 0 0">
      <freejoint name="kambara"/>
      <inertial pos="0 0 0" mass="117.02344546381244" diaginertia="14.08 12.98 16.07"/>
      <site name="kambara/thrust" pos="0 0 0" size="0.02" rgba="1 0 0 1"/>
      <site name="kambara/cob" pos="-0.017 0 0.115" size="0.03" rgba="0 0.6 1 1"/>

      <!-- Kambara is an open frame of about 1.2 m x 1.5 m x 0.9 m: two upper buoyancy hulls, a
           lower electronics enclosure, and five thrusters. -->
      <geom name="hull_port" type="capsule" material="hull" fromto="-0.55 0.45 0.25 0.55 0.45 0.25" size="0.14"/>
      <geom name="hull_starboard" type="capsule" material="hull" fromto="-0.55 -0.45 0.25 0.55 -0.45 0.25" size="0.14"/>
      <geom name="enclosure" type="cylinder" material="frame" fromto="-0.45 0 -0.25 0.45 0 -0.25" size="0.16"/>
      <geom name="frame_fore" type="box" material="frame" pos="0.45 0 0" size="0.02 0.6 0.28"/>
      <geom name="frame_aft" type="box" material="frame" pos="-0.45 0 0" size="0.02 0.6 0.28"/>
      <geom name="thruster_port" type="cylinder" material="thruster" fromto="-0.65 0.62 0.0 -0.45 0.62 0.0" size="0.07"/>
      <geom name="thruster_starboard" type="cylinder" material="thruster" fromto="-0.65 -0.62 0.0 -0.45 -0.62 0.0" size="0.07"/>
      <geom name="thruster_heave" type="cylinder" material="thruster" fromto="0.0 0.0 0.05 0.0 0.0 -0.1" size="0.08"/>
    </body>
  </worldbody>

</mujoco>
