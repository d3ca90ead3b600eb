# Ouster OS1-64 (the RELLIS-3D lidar) as a laser noise model.
# Source: Ouster OS1 datasheet (rev. 1, "OS1 High Resolution Imaging LIDAR"): range repeatability
# (1 sigma) +-1.5 cm at SNR > 250, +-3 cm at SNR 100, +-10 cm at SNR 12; beam divergence 0.13 deg FWHM
# (64 channels); beam diameter 10 mm at the window; range 0.8-120 m (80 % target), 0.8-40 m (10 %).
# Here: the SNR-100 figure for outdoor ground returns; lateral sigma = FWHM / 2.355 per metre,
# i.e. 0.13 deg = 2.27 mrad FWHM -> 0.96 mrad; beam_constant = 10 mm / 2.355.
# Suggested preprocessing: min_range 0.8, max_range 120.
type: laser
range_sigma: 0.03
range_sigma_per_metre: 0.0
beam_constant: 0.0042
beam_angle: 0.00096
