# Microsoft Kinect v1 (structured light) with the axial/lateral model of Nguyen, Izadi & Lovell,
# "Modeling Kinect Sensor Noise for Improved 3D Reconstruction and Tracking" (3DIMPVT 2012):
# sigma_axial = a + b (d - c)^2, sigma_lateral = lateral_factor * d (d = depth along the optical axis).
# Numbers as shipped in ANYbotics/elevation_mapping's config/sensor_processors/kinect (see
# ../shared/research/anchors_gridmap.md, section 1.3): a 0.0012, b 0.0019, c 0.4, lateral 0.001376915.
# Suggested preprocessing: min_range 0.35, max_range 3.0 (the same config's depth cut-offs).
type: structured_light
normal_a: 0.0012
normal_b: 0.0019
normal_c: 0.4
lateral_factor: 0.001376915
