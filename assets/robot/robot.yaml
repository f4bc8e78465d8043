# Physical constants of the maze robot, its sensors and its firmware's motion primitives
# (hardware/firmware/core/robot_core.c holds the firmware's in control ticks; a test keeps them equal).
# Inches where the paper gives inches (converted once, on loading); SI elsewhere.
# The URDF beside this file carries the same geometry in metres.
body:
  diameter_in: 4.5          # paper 3.2
  height_in: 6.0            # paper 3.2, including the white disc
  disc_diameter_in: 4.0     # the white disc the camera looks for
  mass_kg: 0.55
wheels:
  diameter_in: 2.5
  track_in: 3.75            # centre-to-centre distance of the two wheels
servo:                      # Tower Hobbies TS-53, modified for continuous rotation
  no_load_speed_rad_per_s: 4.76   # 0.22 s per 60 degrees at 4.8 V
  stall_torque_n_m: 0.31          # 3.2 kg cm
  ramp_s: 0.06                    # the servo's speed follows its command at most 0 to full in this time
ir:                         # four modulated IR proximity sensors: front, right, back, left
  mount_height_in: 2.5
  mount_radius_in: 2.3      # just outside the body
  detection_range_in: 3.0   # paper 3.2: "detecting objects within a 3-inch distance"
  max_range_in: 4.0         # rays end here; nothing farther returns light
  cone_half_angle_deg: 12.0
  rays: 9                   # centre ray, 4 at half the cone, 4 at its edge
  beam_sigma_deg: 8.0       # emitter/receiver sensitivity falls off as exp(-(angle/sigma)^2)
  distance_offset_in: 0.5   # signal ~ 1 / (d + offset)^2
  ambient_counts: 8         # 8-bit ADC counts with nothing in range
  threshold_counts: 60      # detection threshold in the firmware
  additive_noise_counts: 3.0
line:                       # three emitter/collector pairs at the bottom front
  forward_in: 1.75          # ahead of the robot's centre
  spacing_in: 0.75          # left and right pairs this far from the middle one
  spot_radius_in: 0.1
  black_counts: 30
  white_counts: 220
  threshold_counts: 125
  noise_counts: 8.0
touch:
  threshold_n: 0.5          # bumper normal force that closes the switch
physics:
  time_step_s: 0.01         # one firmware control period is one physics step
  solver_iterations: 10
  wheel_friction: 1.0
firmware:                   # calibration constants of the motion primitives
  drive_command: 1.0        # servo command while driving (1 = full speed)
  turn_command: 0.7         # servo command while turning in place (slower turns slip less)
  square_command: 0.3       # the moving wheel's command while squaring up on a line
  creep_command: 0.3        # both wheels while creeping up to the line
  approach_fast_in: 0.7     # full speed for this far from the cell centre, then creep
  turn_time_per_quarter_s: 0.7257  # measured on the twin with noise off (python -m twin.calibrate)
  turn_time_half_s: 1.4423         # measured likewise (one ramp up and down, not two)
  drive_speed_in_per_s: 6.24     # measured likewise; used to time the last stretch
  line_to_centre_in: 4.75   # from the line under the front sensors to the next cell centre
  debounce_ticks: 2         # consecutive readings that make a line
  to_line_limit_s: 2.0      # no line by then: stop and report a timeout
  square_limit_s: 0.6       # one sensor on the tape, the other not by then: drive on regardless
  settle_ticks: 7           # motors off, wait for the robot to come to rest (> servo ramp)
  move_time_limit_s: 5.0    # watchdog: any command running longer stops the motors
  trim_per_square_tick: 0.002  # a straight move's squaring slows the faster servo by this a period
  trim_limit: 0.06          # ... up to this share of its speed
noise:                      # standard deviations at noise scale 1
  servo_mismatch: 0.005     # fixed per robot: each servo's speed gain left after trimming (0.5 %)
  servo_jitter: 0.01        # drawn per motion primitive
  camera_counts: 2.0        # gray levels of lens and sensor noise
