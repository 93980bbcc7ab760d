# projdyn identify: base parameters by weighted least squares
robot: planar_2r
base_parameters:
  - { name: ZZ1R, value: 1.5e-1, relative_std_dev_percent: 1e-1 }
  - { name: MX1R, value: 2.0e-1, relative_std_dev_percent: 1e-1 }
  - { name: ZZ2, value: 3.0e-2, relative_std_dev_percent: 1e-1 }
