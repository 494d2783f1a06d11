# FR23 indoor aircraft: Twisted Hobbys Edge 540 EPP, flat-plate component model of thesis §3.1
# (eq. 3.1–3.2). Loaded by aerobat::model::loadAirframe (model/include/aerobat/model/airframe.hpp).
#
# Sources (see /work/shared/reference/airframes.md):
#   FR23     Basescu et al., "Agile Fixed-Wing UAVs for Urban Swarm Operations", Field Robotics 3
#            (2023), §5: span, mass, propeller, identified area scales, gammas, C_bd, a_t, b_t.
#   McFoamy  joshlevin88/McFoamy-Optimal-Control, Config Files/McFoamy_Geom.m and the figures in
#            airframes.md (0.484 kg, 0.864 m span). FR23 publishes no geometry or inertia for the
#            Edge, so everything marked "derived:" is the McFoamy value scaled to the Edge by
#            k = 0.61 / 0.864 = 0.706 (lengths), k^2 = 0.498 (areas) and
#            m span^2 = (0.120 * 0.61^2) / (0.484 * 0.864^2) = 0.1236 (inertia).
#
# Frames: body x forward, y left, z up; positions in metres from the centre of mass (c.g.).
# "Station" = mm aft of the propeller plane: McFoamy_Geom.m section x * k, read here as each
# section's leading edge (wing 150, tail 505, fin 522), with plate centres of pressure at the
# quarter chord of the plate and hinges at leading edge + (chord - flap chord). The c.g. sits at
# station 190 (derived: McFoamy hand-measured c.g. 270 mm * k), so x = (190 - station) / 1000.
# Inertia: ixy, ixz, iyz are tensor entries J_xy, J_xz, J_yz in these axes. The McFoamy values
# are read as products of inertia P = integral of x z dm (etc.) in its FRD axes; flipping y and
# z gives J_xy = P_xy, J_xz = P_xz, J_yz = -P_yz.
#
# Deflection signs (airframe.hpp): d_a > 0 right aileron trailing edge down (roll left),
# d_e > 0 trailing edge down (nose down), d_r > 0 trailing edge left (nose left). A plate's
# positive deflection moves its trailing edge towards -normal; `sign` maps the state deflection.
#
# Checked with the trim solver (tests/model/trim_test.cpp): level trims exist from 3 to 12 m/s.

name: edge540
mass_kg: 0.120                       # FR23 §5
inertia_kg_m2:                       # tensor entries about the c.g., body axes
  ixx: 0.000485                      # derived: McFoamy 0.003922 * 0.1236
  iyy: 0.00197                       # derived: McFoamy 0.015940 * 0.1236
  izz: 0.00239                       # derived: McFoamy 0.019340 * 0.1236
  ixy: 0                             # derived: left-right symmetric airframe (McFoamy's 0.000303 is CAD asymmetry)
  ixz: 0.0000545                     # derived: McFoamy 0.000441 * 0.1236 (source sign convention not stated; small)
  iyz: 0                             # derived: left-right symmetric airframe
air_density_kg_m3: 1.225             # ISA sea level (indoor flight)
collision_radius_m: 0.31             # derived: half span 0.305 m (FR23 0.61 m span), rounded up
profile_drag_area_m2: 0.0            # FR23 §5: C_bd = 0

propeller:
  position_m: [0.190, 0, 0]          # derived: prop plane at station 0, on the thrust line through the c.g.
  disk_area_m2: 0.0248               # FR23 §5: 7x3.5 in propeller, S_disk = pi (0.0889 m)^2
  a_t: -4.9167                       # FR23 §5 (1/s; time constant 0.2 s)
  b_t: 9.6466                        # FR23 §5 (N/s; max thrust -b_t/a_t = 1.96 N, T/W 1.67)

limits:
  deflection_max_rad: [0.5236, 0.8727, 0.8727]  # derived: McFoamy limits aileron ±30°, elevator ±50°, rudder ±50°
  surface_rate_max_rad_s: [10, 10, 10]          # derived: micro servos, 8–13 rad/s (airframes.md)
  speed_range_mps: [4, 12]                      # airframes.md: flight speed 4–12 m/s

# Effective area = area_m2 * area_scale. Fixed plates: position_m is the centre of pressure
# (derived: quarter chord of the plate). Control surfaces: position_m is the hinge point and
# hinge_to_cp_m = l_s, half the flap chord (airframes.md). backwash = gamma of eq. 3.2.
surfaces:
  wing_left:                         # fixed wing panel (root section + the part ahead of the aileron)
    area_m2: 0.02615                 # derived: McFoamy (0.1754 - 2 * 0.0349) / 2 * k^2
    area_scale: 1.7                  # FR23 §5: identified wing area x1.7
    normal: [0, 0, 1]
    position_m: [0.010, 0.129, 0]    # derived: station 180 (quarter chord), area centroid y 183 mm * k
    backwash: 0                      # derived: FR23 identifies gammas for the control surfaces only
  wing_right:
    area_m2: 0.02615                 # as wing_left
    area_scale: 1.7                  # FR23 §5
    normal: [0, 0, 1]
    position_m: [0.010, -0.129, 0]
    backwash: 0
  aileron_left:
    area_m2: 0.01745                 # derived: McFoamy 0.0349 per side * k^2
    normal: [0, 0, 1]
    position_m: [-0.034, 0.170, 0]   # derived: hinge at station 224, centre y 0.24 m * k
    hinge_to_cp_m: 0.034             # derived: half of the 67 mm flap chord
    deflection: aileron
    sign: -1                         # left aileron = -d_a (DESIGN.md §3)
    backwash: 0.1                    # FR23 §5: gamma_al = 0.1
  aileron_right:
    area_m2: 0.01745
    normal: [0, 0, 1]
    position_m: [-0.034, -0.170, 0]
    hinge_to_cp_m: 0.034
    deflection: aileron
    sign: 1
    backwash: 0.1                    # FR23 §5: gamma_ar = 0.1
  horizontal_fuselage:
    area_m2: 0.008                   # derived: top view of the profile fuselage and cowl, ~0.45 m x 18 mm
    area_scale: 1.7                  # FR23 §5: identified horizontal-fuselage area x1.7
    normal: [0, 0, 1]
    position_m: [0.040, 0, 0]        # derived: station 150, quarter length of a 0.6 m fuselage
  vertical_fuselage:
    area_m2: 0.0468                  # derived: McFoamy fuselage side 0.094 m^2 * k^2
    normal: [0, 1, 0]
    position_m: [-0.010, 0, 0]       # derived: station 200, between quarter length and centroid
  stabilizer:                        # fixed part of the horizontal tail
    area_m2: 0.0035                  # derived: McFoamy tail 0.047 - elevator 0.040, * k^2
    normal: [0, 0, 1]
    position_m: [-0.321, 0, 0]       # derived: station 511 (quarter chord of the 20 mm fixed strip)
    backwash: 0.3                    # derived: same stream tube as the elevator (FR23 gamma_e)
  elevator:
    area_m2: 0.0199                  # derived: McFoamy 0.040 * k^2
    normal: [0, 0, 1]
    position_m: [-0.335, 0, 0]       # derived: hinge at station 525
    hinge_to_cp_m: 0.040             # derived: half of the 79 mm flap chord
    deflection: elevator
    sign: 1
    backwash: 0.3                    # FR23 §5: gamma_e = 0.3
  fin:                               # fixed part of the vertical tail
    area_m2: 0.0066                  # derived: McFoamy fin + rudder 0.0383 - rudder 0.025, * k^2
    normal: [0, 1, 0]
    position_m: [-0.345, 0, 0.042]   # derived: station 535, area centroid 59 mm above the c.g. * k
    backwash: 0.1                    # derived: same stream tube as the rudder (FR23 gamma_r)
  rudder:
    area_m2: 0.01246                 # derived: McFoamy 0.025 * k^2
    area_scale: 0.75                 # FR23 §5: identified rudder area x0.75
    normal: [0, -1, 0]               # -y so that a positive deflection moves the trailing edge left
    position_m: [-0.385, 0, 0.042]   # derived: hinge at station 575
    hinge_to_cp_m: 0.041             # derived: half of the 81 mm flap chord
    deflection: rudder
    sign: 1
    backwash: 0.1                    # FR23 §5: gamma_r = 0.1
