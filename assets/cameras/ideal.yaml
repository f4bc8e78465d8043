# The ideal overhead camera: a pinhole 10 ft straight above the maze centre, north up,
# evenly lit, in focus, 512 x 480, the robot's usual sensor noise, no compression.
name: ideal
