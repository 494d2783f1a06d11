# McFoamy (0.484 kg, 0.864 m span foam aerobat) in the flat-plate component model of thesis
# §3.1 — a second, larger airframe to check that nothing is tuned to the Edge 540 alone.
# Loaded by aerobat::model::loadAirframe (model/include/aerobat/model/airframe.hpp).
#
# Source: joshlevin88/McFoamy-Optimal-Control, Config Files/McFoamy_FM.m and McFoamy_Geom.m
# (Khan & Nahon component model), figures summarised in /work/shared/reference/airframes.md.
# That model uses lifting-surface coefficients and propeller maps; this file keeps its geometry,
# mass and inertia, and takes everything the flat-plate model needs beyond them from the FR23
# identification of the similar Edge 540 (marked "derived:").
#
# Geometry: McFoamy_FM.m gives per-section area, chord, flap chord and the section reference
# point (x, y, z) in mm from the propeller plane, x aft negative, y right, z down, with the
# c.g. at (-238.58, 0, 5.89). Here: body x forward, y left, z up, metres from that c.g.
# Each component is lumped into one plate per side at its area-weighted reference point
# (the section points are taken as quarter-chord points, so flap hinges sit at
# leading edge + (chord - flap chord) with leading edge = reference + chord / 4).
# Inertia: ixy, ixz, iyz are tensor entries J_xy, J_xz, J_yz in these axes. The source values
# are read as products of inertia P = integral of x z dm (etc.) in its FRD axes; flipping y and
# z gives J_xy = P_xy, J_xz = P_xz, J_yz = -P_yz.
#
# Deflection signs (airframe.hpp): d_a > 0 right aileron trailing edge down (roll left),
# d_e > 0 trailing edge down (nose down), d_r > 0 trailing edge left (nose left).

name: mcfoamy
mass_kg: 0.484                       # McFoamy Constants.m
inertia_kg_m2:
  ixx: 0.003922                     # airframes.md (McFoamy), kg m^2
  iyy: 0.015940
  izz: 0.019340
  ixy: 0.000303
  ixz: 0.000441
  iyz: 0.000030                     # -P_yz, source -0.000030
air_density_kg_m3: 1.225             # McFoamy_FM.m
collision_radius_m: 0.44             # derived: half span 0.432 m, rounded up
profile_drag_area_m2: 0.0            # derived: FR23 Edge 540 C_bd = 0

propeller:
  position_m: [0.2386, 0, 0.0059]    # McFoamy_FM.m: prop plane at the origin, c.g. (-238.58, 0, 5.89) mm
  disk_area_m2: 0.0507               # McFoamy_Geom.m: 254 mm propeller
  a_t: -4.9167                       # derived: FR23 Edge 540 time constant (0.2 s)
  b_t: 38.9                          # derived: Edge 540 T/W 1.67 -> max thrust 7.9 N = -b_t / a_t

limits:
  deflection_max_rad: [0.5236, 0.8727, 0.8727]  # airframes.md (McFoamy): ±30°, ±50°, ±50°
  surface_rate_max_rad_s: [10, 10, 10]          # derived: micro servos, 8–13 rad/s (airframes.md)
  speed_range_mps: [5, 12]                      # derived: flight speed 4–12 m/s (airframes.md); heavier wing loading

surfaces:
  wing_left:                         # wing sections 1-7 minus the aileron flaps, one side
    area_m2: 0.05279                 # McFoamy_FM.m: 0.08768 section area - 0.03489 flap area
    area_scale: 1.7                  # derived: FR23 Edge 540 identified wing area x1.7 (flat plate under-predicts lift)
    normal: [0, 0, 1]
    position_m: [0.0419, 0.183, 0]   # fixed-part quarter chord (-196.7 mm), area centroid y 183 mm
  wing_right:
    area_m2: 0.05279
    area_scale: 1.7
    normal: [0, 0, 1]
    position_m: [0.0419, -0.183, 0]
  aileron_left:
    area_m2: 0.03489                 # McFoamy_FM.m: sum of span * flap chord, sections 2-7
    normal: [0, 0, 1]
    position_m: [-0.0334, 0.241, 0]  # hinge at -272 mm, flap-area centroid y 241 mm
    hinge_to_cp_m: 0.0475            # half the 95 mm mean flap chord (airframes.md: l_s ~ half flap chord)
    deflection: aileron
    sign: -1
    backwash: 0.1                    # derived: FR23 Edge 540 gamma_a
  aileron_right:
    area_m2: 0.03489
    normal: [0, 0, 1]
    position_m: [-0.0334, -0.241, 0]
    hinge_to_cp_m: 0.0475
    deflection: aileron
    sign: 1
    backwash: 0.1
  vertical_fuselage:
    area_m2: 0.0939                  # McFoamy_FM.m body sections 1-4
    normal: [0, 1, 0]
    position_m: [0.0335, 0, 0.0073]  # reference x -205.09 mm, area-weighted z
  stabilizer:
    area_m2: 0.00713                 # McFoamy_FM.m tail sections minus flaps, both sides
    normal: [0, 0, 1]
    position_m: [-0.451, 0, 0]       # quarter chord of the fixed strip (-690 mm)
    backwash: 0.3                    # derived: FR23 Edge 540 gamma_e
  elevator:
    area_m2: 0.04005                 # McFoamy_FM.m tail flap area, both sides
    normal: [0, 0, 1]
    position_m: [-0.462, 0, 0]       # hinge at -700 mm
    hinge_to_cp_m: 0.0587            # half the 117.5 mm mean flap chord
    deflection: elevator
    sign: 1
    backwash: 0.3                    # derived: FR23 Edge 540 gamma_e
  fin:
    area_m2: 0.01318                 # McFoamy_FM.m rudder sections minus flaps
    normal: [0, 1, 0]
    position_m: [-0.478, 0, 0.059]   # quarter chord of the fixed part (-716 mm), area-weighted z
    backwash: 0.1                    # derived: FR23 Edge 540 gamma_r
  rudder:
    area_m2: 0.02513                 # McFoamy_FM.m rudder flap area
    normal: [0, -1, 0]               # -y so that a positive deflection moves the trailing edge left
    position_m: [-0.538, 0, 0.059]   # hinge at -776 mm
    hinge_to_cp_m: 0.0589            # half the 117.8 mm mean flap chord
    deflection: rudder
    sign: 1
    backwash: 0.1                    # derived: FR23 Edge 540 gamma_r
