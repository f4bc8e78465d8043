# How surfaces return IR light (paper 3.2): paper-lined blocks reflect well and evenly, raw
# wood scatters at "many different angles", which makes detection uncertain.
#   reflectance       fraction of IR returned at normal incidence (relative, 0..1)
#   exponent          return ~ cos(incidence)^exponent
#   normal_sigma_deg  random tilt of the micro-surface seen by each ray (roughness)
#   dropout           chance that one ray returns nothing (a cavity, a grain edge)
#   reading_sigma     log-normal spread of a whole reading
# The random parts scale with the twin's noise scale and roughness scale.
smooth:
  reflectance: 0.85
  exponent: 1.5
  normal_sigma_deg: 2.0
  dropout: 0.0
  reading_sigma: 0.12
rough:
  reflectance: 0.70
  exponent: 1.0
  normal_sigma_deg: 35.0
  dropout: 0.12
  reading_sigma: 0.8
border:
  reflectance: 0.75
  exponent: 1.2
  normal_sigma_deg: 10.0
  dropout: 0.02
  reading_sigma: 0.2
