# Pose estimation and the reactive grasping rig ("Pose Estimation", "Reactive Grasping
# Protocol", "Reactive Grasping Experiment"). Stages grasp_* read only this group, `seed`, `paths`.

# "The grasping process was repeated 10 times for each type of instrument" (per protocol).
trials_per_instrument: 10
# arg: the adaptive controller (beyond the paper, its future work; rsn.grasp.control.adaptive).
protocols: [olg, rg, arg]
# The powered study (paired, >= 50 scenes per type, batches for the spread between them) and
# the sensitivity study (added orientation error, fewer scenes per level to fit the time
# budget). The paper row is the powered study's first trials_per_instrument scenes and the
# sensitivity study's 0 level its first scenes (rsn.grasp.grasp_simulate).
studies:
  powered:
    scenes_per_type: 50
    batch_size: 10
  # The dose-response study: OLG and RG at >= 6 levels of added orientation error with >= 40
  # scenes per level (rsn.grasp.analysis.comparison.dose_response fits a logistic curve to each).
  sensitivity:
    scenes_per_type: 8
    added_angles_deg: [0, 3, 6, 9, 12, 15]
    protocols: [olg, rg]
# Where grasp_analyse reads traces: "sim" = the rig's (paths.grasp_traces), "logs" = a folder
# of real force logs in the same format (rsn.grasp.analysis.traces), given in `logs`. The folder is a
# DVC dependency of grasp_analyse (dvc.yaml `${grasp.logs}`; a path outside the repository works
# too), so new or changed logs rerun it; the default holds only its README.
source: sim
logs: logs/grasp
# Share of trials whose target pile is a standing group (the rest lie flat); the paper's
# Figure 12 tray has both; it gives no share.
standing_fraction: 0.4
# Simulated seconds the piles settle (all dynamic) before the camera looks; afterwards piles
# farther than dynamic_margin_mm from the target pile are frozen where they settled.
settle_s: 0.5
dynamic_margin_mm: 30

# sigma_ref is "chosen optimally based on a separate validation dataset": rig scenes whose
# flat/standing truth is known, drawn from their own random stream (not the trials' scenes).
validation:
  scenes: 60

rig:
  # Fixed physics step (s) and constraint-solver iterations (Bullet's default is 50); the
  # sensor mount's springs are integrated implicitly (rsn.grasp.sim.end_effector), so 1/240 s is stable;
  # at 1/160 s a 1.5 mm scalpel sinks into the tray in half the settled scenes.
  time_step: 0.004166666666666667
  solver_iterations: 10
  # "sampled at 5 Hz rate" (the trace); the guarded moves read the sensors at guard_hz.
  sample_hz: 5
  guard_hz: 120
  # The paper gives no dimensions: a 20 mm electromagnet disc, 10 mm thick, 120 g with its plate.
  disc_radius: 0.010
  disc_thickness: 0.010
  disc_mass: 0.12
  # Sensors of the cross at 8 mm from the axis (Figure 7): force-sensing resistors under rubber
  # pucks, 4 N/mm each (0.19 mm travel at 0.75 N), preloaded 2 N, a placement/gain imbalance
  # of up to 10 % (what the paper's calibration compensates) and 0.01 N read-out noise.
  sensor_radius: 0.008
  sensor_stiffness: 4000.0
  sensor_preload: 2.0
  sensor_gain_spread: 0.10
  sensor_noise: 0.01
  # Damping ratio of the mount's springs; the guide's lateral stiffness (N/m).
  mount_damping: 0.7
  lateral_stiffness: 20000.0
  # Dry steel on steel: the magnet face's friction on what it touches.
  face_friction: 0.5
  # The arm's force limit (N): beyond this summed axial load the wrist gives way along its
  # axis at the guard rate (rsn.grasp.sim.end_effector; the paper names no arm: an assumption). .inf: none.
  wrist_max_force: 6.0
  # How fast the arm gives way beyond it (m/s): twice the approach speed, so it keeps pace.
  wrist_give_speed: 0.05
  # Face elements of the magnet (rings of 6k points around a centre point).
  face_rings: 3
  magnet:
    # A 20 x 15 mm 12 V DC holding electromagnet: 25 N on thick mild steel at zero gap; its
    # equivalent iron gap g0 (half force at 0.25 mm); stainless steel's share; the thickness
    # that carries the full flux; the shear a held part resists as a share of its pull (a
    # fifth, as datasheets quote for a sliding load); the pull on steel touching a held part
    # at full flux (N, in all, whatever its number of contact points); the rays' reach (m).
    # rsn.grasp.sim.magnet.
    holding_force: 25.0
    gap_scale: 0.0006
    material: 0.7
    saturation_thickness: 0.001
    friction: 0.2
    propagation_force: 0.5
    reach: 0.015

# The adaptive protocol arg (rsn.grasp.control.adaptive): at the top of RG's lift, turn the face down
# over level_s, sense the held load over sense_s (the mean of the last window_reads guard
# reads); if it exceeds one instrument of the target's type by margin_g (half the lightest,
# the scalpel), set the current share to start_current (an extra that lets go above it pulls
# less than twice its weight at full current), then lower it by current_step, sensing
# window_reads reads after settle_reads reads (the disc's recoil when a part lets go) at each
# step, until the load is one instrument's or the current is min_current (a scalpel seated
# on the whole face still holds there); wait clear_s for what let go to fall out of reach,
# then back to full current; while nothing hangs (the load below margin_g: an empty lift, or
# all shed), switch off and go back for the target with RG's approach from the same plan, at
# most `regrasps` times.
# masses_g: the per-type catalogue masses the robot knows from the recognised type
# (rsn.grasp.sim.instruments).
adaptive:
  level_s: 0.3
  sense_s: 0.15
  window_reads: 6
  settle_reads: 6
  start_current: 0.7
  current_step: 0.05
  min_current: 0.15
  clear_s: 0.15
  margin_g: 7.5
  regrasps: 1
  masses_g:
    retractor: 104
    scalpel: 15
    babcock: 37
    scissors: 69
    hemostat: 41

calibration:
  # Eq. 6's max: the face tilted so only one sensor's rim touches, pressed past contact (held
  # at the arm's force limit: one sensor reads about 6 N, 4.5 N above its preload).
  tilt_deg: 20
  press_mm: 3
  # The theta-to-tilt gain is fitted at these tilts on the calibration plate (rsn.grasp.control.sensor_calibration).
  gain_tilts_deg: [1.0, 2.0, 3.0]

camera:
  # The rig's depth camera: a top view at 1 mm/pixel (a Kinect v1 at ~0.7 m sees ~1.1 mm per
  # pixel), 8-bit like the dataset's depth_N.jpg: level = offset + height_mm * levels_per_mm.
  # model: kinect = the image formation fitted on the dataset's depth images by stage
  # grasp_depth_model (blur, correlated noise, washed-out steel, holes, JPEG;
  # rsn.grasp.perception.depth_model), ideal = the exact height plus white noise N(0, depth_noise).
  model: kinect
  roi: [0.26, 0.17]
  resolution: 0.001
  depth_offset: 128
  depth_levels_per_mm: 1.0
  depth_noise: 1.0

# Stage grasp_depth_model (rsn.grasp.grasp_depth_model): the dataset's depth images measured
# (rsn.grasp.perception.depth_statistics) and the kinect camera fitted to half of them.
depth_model:
  # Synthetic rig scenes per kind (isolated instrument, pile) and half (fit, test).
  scenes_per_kind: 8
  # A rig pile's mask: the convex hull of its pixels grown by this much (px), as loose as the
  # dataset's hand-drawn LabelMe polygons.
  hull_grow_px: 3
  # The KS test of the tray patches' noise draws this many patches per scene on each side; the
  # model passes with every camera statistic in the real scenes' 95 % range and KS p > ks_alpha.
  ks_patches_per_scene: 10
  ks_alpha: 0.05
  # The dataset's bare tray: the mayo mask eroded and the piles grown by margin_px, less what
  # stands more than tray_band levels off the tray's surface smoothed over smooth_px (towels).
  regions:
    margin_px: 6
    tray_band: 6
    smooth_px: 41
  # rsn.grasp.perception.depth_statistics.Settings: plane-fit patch (px); profiles across pile edges
  # (half-length, spacing, minimum step in patch-noise std and in grey levels); the tray ring
  # of a pile's standout (px); the boundary band of the holes' pattern (px).
  measure:
    patch: 8
    edge_profile_px: 10
    edge_spacing_px: 6
    min_step: 4.0
    min_step_grey: 30
    ring_px: [4, 14]
    edge_px: 3
  # The fit's candidates (rsn.grasp.grasp_depth_model.fit).
  grid:
    noise_levels: [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4, 2.7, 3.0]
    noise_correlation_px: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
    white_levels: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0]
    blur_px: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0]
    # Not identifiable: thin steel's read height is gain x 1.5-4 mm + bias, one number; and the
    # dataset's packs stand out at least as far as the rig's under an exact camera (9.7 against
    # 7.7 levels), so tall steel is not washed out. Fixed at 1; the bias is fitted.
    steel_gain: [1.0]
    steel_bias_mm: [-4.0, -3.0, -2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]
  # The real statistics' intervals: percentile bootstrap over the test half's scenes.
  bootstrap:
    resamples: 2000
    confidence: 0.95

pose:
  hough:
    canny_low: 20
    canny_high: 60
    hough_threshold: 15
    min_line_length: 15
    max_line_gap: 3
    angle_bin_deg: 10
  # The front instrument: the scan line's first run of heights within step_mm; the aim is its
  # middle, at most max_inset_mm from the contour. A flat pile's normal: a plane through the
  # depth pixels within patch_mm of the aim (rsn.grasp.perception.camera).
  step_mm: 1.5
  max_inset_mm: 12
  patch_mm: 6
  # A standing pile's face tilt: slope of the depth profile over its first mm at the grasp end.
  slope_window_mm: 8
  max_tilt_deg: 70

noise:
  # On top of what the rig's own depth estimate gets wrong (measured per trial): the hand-eye
  # calibration's residual, a few mm (position, per axis, 1 sigma) and about a degree (per tilt
  # axis, 1 sigma), the size eye-to-hand calibrations of a Kinect v1 report. The paper gives none.
  position_mm: 2.0
  angle_deg: 1.0

control:
  standoff_mm: 20
  approach_mm_s: 25
  # The guarded move: this far before the estimated surface it slows to slow_mm_s; speed
  # changes ramp at accel_mm_s2.
  accel_mm_s2: 200
  slow_mm: 6
  slow_mm_s: 6
  # OLG's approach (rsn.grasp.studies.paired_scene): guarded = RG's guarded approach and press without
  # the orientation servo (the paper: RG "additionally used force sensors to correct the
  # orientation"); drive = travel press_mm past the estimated surface at approach_mm_s, the
  # press bounded only by the arm's force limit (rig.wrist_max_force).
  olg_approach: guarded
  press_mm: 3
  # RG: give up looking for contact this far past the estimated surface.
  overtravel_mm: 12
  # The guarded approach (RG, and a guarded OLG): contact = the four normalised forces sum to
  # this ("a sharp increase"; ~0.2 N: Eq. 6's max is one sensor pressed at the arm's limit);
  # then press on to press_threshold (~2.2 N) so that the disc seats on its sensors.
  contact_threshold: 0.05
  press_threshold: 0.5
  # "theta_r was set to 0"; the tolerance Delta theta_r is not given: 1.5 degrees.
  theta_r_deg: 0
  tolerance_deg: 1.5
  # The correction (the paper gives no controller): per guard read turn by servo_gain x the
  # tilt estimate, at most turn_rate_deg_s; done after settle_reads reads within tolerance or
  # servo_s seconds.
  servo_gain: 0.3
  turn_rate_deg_s: 60
  settle_reads: 6
  servo_s: 1.5
  move_s: 0.3
  # Lift clear of the piles (standing groups are up to ~37 mm tall) before moving across.
  lift_mm: 80
  lift_s: 0.4
  transfer_s: 0.6
  release_height_mm: 25

bench:
  # The sensing bench (rsn.grasp.grasp_sensing_bench): plate tilts in `azimuths` azimuths; each
  # instrument flat, the wrist tilted; the goal's tilt range.
  plate_tilts_deg: [0, 2.5, 5, 7.5, 10, 15, 20, 25, 30]
  azimuths: 8
  instrument_tilts_deg: [0, 5, 10, 15, 20]
  instrument_azimuths: [0, 90]
  goal_max_tilt_deg: 20

# Clearing a whole tray (rsn.grasp.studies.tray_clearing): the Figure 12 tray of 31 instruments,
# `trays` seeded trays, each cleared under every protocol from the same settled start (paired).
# The next pile: fewest failures in a row, then the highest (rsn.grasp.sim.full_tray).
tray:
  trays: 20
  protocols: [olg, rg, arg]
  # The attempt budget: 3 x 31 attempts per tray.
  attempts_per_instrument: 3
  # The camera's overview of the whole tray that chooses the next pile (m per pixel; the pile
  # itself is planned from the 1 mm view of `camera`), and the pixels a pile must show.
  overview_resolution: 0.004
  min_pixels: 4
  # The pile's 1 mm view casts rays only within its bounding box grown by this margin (the
  # plan reads the pile's pixels and 2-4 around them; the rest of the view is the same tray).
  view_margin_mm: 10
  # The figure: tray `figure_tray` before, every `snapshot_every` attempts, and at the end.
  figure_tray: 0
  snapshot_every: 10
  # Intervals: percentile bootstrap over trays (the tray is the unit: attempts on one tray are
  # not independent), `resamples` draws at `confidence`.
  bootstrap:
    resamples: 2000
    confidence: 0.95

figure:
  # Figure 6 is drawn for this dataset image (original id) and pile (LabelMe object, 1-based).
  original: 1
  pile: 1

# Stage grasp_analyse's own settings (rsn.grasp.grasp_analyse); the sensing bench's headline
# range is bench.goal_max_tilt_deg.
analysis:
  # Coverage of every interval: Wilson on each rate, Newcombe's on each paired difference.
  confidence: 0.95
  # The dose-response curves' intervals: percentile bootstrap over each level's scenes
  # (rsn.grasp.analysis.comparison.dose_response), this many resamples.
  dose_resamples: 1000
  # The type whose share of all false alarms is reported ("62% of all the false alarms ...
  # occurred when picking the scalpel, since it is one of the lightest instruments").
  light_instrument: scalpel
