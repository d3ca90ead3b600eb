resolution: 0.2
length_x: 10
sensor: kinect_v1
