# A cheap camera badly mounted: more tilt, soft focus, wide-angle barrel distortion, strong
# light fall-off, flicker, noisy sensor, heavy compression, 320 x 240.
name: poor
width_px: 320
height_px: 240
field_margin: 0.12
tilt_deg: 8.0
tilt_toward_deg: 200.0
offset_east_m: 0.146     # aimed at the centre: 10 ft x tan 8 deg, away from where it leans
offset_north_m: 0.402
roll_deg: -3.0
blur_px: 1.5
gradient: 0.40
vignetting: 0.30
k1: -0.20
k2: 0.03
flicker: 0.10
noise_counts: 6.0
jpeg_quality: 40
supersample: 2           # the sensor integrates each pixel: render 2x finer, average
