# The study's hypoid gear pair: a heavy truck drive axle, face-milled (Gleason, ISO 23509
# Method 1). The published study gives no gear table; the data below are a gear designer's
# choices for a 10/41 single-reduction truck axle. Trade units: mm, degrees, GPa, r/min.
name: hypoid_truck
description: >
  Heavy truck single-reduction axle, face-milled hypoid, z = 10/41, a = 38 mm, de2 = 420 mm
  (ISO 23509 Method 1 blank)
method: 1
process: face_milling
Sigma: 90.0            # shaft angle (deg)
a: 38.0                # hypoid offset (mm), pinion below centre; a/de2 = 0.09
z1: 10
z2: 41
de2: 420.0             # outer pitch diameter of the ring gear (mm)
b2: 62.0               # ring gear face width (mm), b2/Re2 = 0.28 (guideline <= 0.3)
beta_m1: 50.0          # desired pinion mean spiral angle (deg), usual for truck hypoid pinions
rc0: 152.4             # cutter radius (mm): 12 in nominal face-mill cutter
hand1: left            # left-hand pinion, right-hand ring gear (drive on the pinion concave flank)
alpha_dD: 22.5         # design pressure angles (deg), 22.5 deg is the Gleason hypoid standard
alpha_dC: 22.5
f_alim: 1.0            # full limit-pressure-angle correction: equal effective pressure angles
data_type: II
# Mean addendum factor of the wheel: ISO 23509 Annex C recommendation for spiral bevel and hypoid
# gears, c_ham = 0.210 + 0.290/u^2 with u = 41/10 (the same rule gives 0.24737 in sample F.2).
c_ham: 0.2273
k_d: 2.0               # depth factor: working depth hmw = 2 m_mn (Gleason standard depth)
k_c: 0.125             # clearance factor: c = 0.125 hmw (Gleason standard clearance)
# Thickness factor: balances bending strength of the 10-tooth pinion and the 41-tooth wheel;
# 0.10 is the usual value for ratios around 4 (sample F.3 uses 0.1 at u = 3.2).
k_t: 0.10
# Outer transverse backlash: 0.25 to 0.33 mm is the range recommended for outer transverse
# modules of 10 to 12.7 mm (met2 = 10.24 mm here); the middle of it.
backlash: {kind: outer_transverse, value: 0.30}
# Depthwise taper: modified slot width (ISO 23509 Annex C.5), the taper of face-milled gears cut
# by the completing (duplex-type) process with a cutter this size; smaller than the duplex taper
# where that would exceed 1.3 x the standard taper.
taper: {kind: modified_slot_width}
limits:
  max_face_width_ratio: 0.35
  max_face_width_modules: 12
  max_offset_ratio: 0.25
  undercut: error
material:
  youngs_modulus: 206.0   # GPa, case-hardened steel (e.g. 20MnCr5 / SAE 8620)
  poisson_ratio: 0.3
  density: 7850.0         # kg/m3
operation:
  pinion_speed: 60.0      # r/min: mesh frequency z1 n1 / 60 = 10 Hz (quasi-static roll)
  pinion_torque: 5000.0   # N m, reference pinion torque of a heavy truck axle (informative)
pinion_body:              # straddle-mounted pinion with integral shaft (mm)
  bore_diameter: 0.0      # solid
  inner_seat_diameter: 75.0   # head-side taper roller bearing seat
  inner_seat_length: 60.0
  outer_seat_diameter: 60.0   # outer bearing seat and spline end to the yoke
  outer_seat_length: 110.0
  nose_diameter: 40.0     # pilot (spigot) bearing seat in front of the toe
  nose_length: 30.0
gear_body:                # ring gear bolted to the differential case flange (mm)
  bore_diameter: 250.0    # pilot bore on the differential case
  mounting_face_distance: 30.0   # mounting face 30 mm behind the heel root point
  bolt_circle_diameter: 280.0
  bolt_count: 12
  bolt_hole_diameter: 14.0       # M16 tapped holes (core diameter)
  bolt_hole_depth: 25.0
# Both pinion flanks by local synthesis (the coast flank was the exact conjugate before).
machine_settings:
  pinion:
    synthesize_sides: [drive, coast]
    # Pinion cutter blade edge radius (mm), generating the pinion root fillet: about 0.15 m_mn
    # (m_mn = 6.89 mm), the usual 1.0 mm of face-mill blades for this module. Upper limit from the
    # point width (mean normal slot width at the pinion root, 3.1 mm): 2.3 mm.
    edge_radius: 1.0
design_targets:
  # Mean contact point on the gear flank (docs/hypoid_geometry.md, Method 3): face = fraction of
  # the face width from the toe (0) to the heel (1) along the pitch generatrix; profile = fraction
  # of the working depth at that face position from the lowest line the pinion tip reaches (0) to
  # the gear tip (1). Mid-face, mid-depth: the usual centred pattern of an unloaded bearing check.
  mean_contact_point: {face: 0.5, profile: 0.5}
  # Contact-path angle on the gear projected tooth plane (deg from the pitch generatrix toward the
  # heel, path oriented toward the tip). Drive 30 deg: the usual toe-to-heel bias of a face-milled
  # hypoid. Coast 150 deg, the mirror image: the coast (concave gear) flank's conjugate contact
  # lines run at 20 deg on this plane (drive: 151 deg), so a 30 deg coast path would lie almost
  # along them and cannot be localised; 150 deg crosses them at 50 deg as the drive path does (59).
  path_angle: {drive: 30.0, coast: 150.0}
  ellipse_length_fraction: [0.25, 0.30]           # contact ellipse length over face width
  te_amplitude: 8.0                               # unloaded transmission error amplitude (arcsec)
