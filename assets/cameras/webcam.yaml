# A good USB webcam on a boom: a little to the side and tilted to aim at the maze, a little
# out of focus, lit by ceiling lights, JPEG from its driver.
name: webcam
field_margin: 0.10
tilt_deg: 4.0
tilt_toward_deg: 60.0
offset_east_m: -0.185    # aimed at the centre: 10 ft x tan 4 deg, away from where it leans
offset_north_m: -0.107
roll_deg: 1.5
blur_px: 1.0
gradient: 0.25
vignetting: 0.15
k1: -0.08
k2: 0.01
flicker: 0.05
noise_counts: 3.0
jpeg_quality: 70
supersample: 2           # the sensor integrates each pixel: render 2x finer, average
