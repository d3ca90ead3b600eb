# Velodyne VLP-32C (Ultra Puck) as a laser noise model.
# Source: VLP-32C user manual 63-9325 (specifications): range accuracy up to +-3 cm (typical),
# range up to 200 m, vertical field of view +15 to -25 deg. The manual's beam divergence figure was
# not re-read for this preset: 3 mrad (horizontal) is the Puck family's figure (VLP-16 manual,
# 63-9243); taken as FWHM -> sigma 3 / 2.355 = 1.27 mrad per metre. Check your unit's manual.
# Suggested preprocessing: min_range 1.0, max_range 200.
type: laser
range_sigma: 0.03
range_sigma_per_metre: 0.0
beam_constant: 0.0
beam_angle: 0.00127
