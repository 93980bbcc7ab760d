robot: phantom_omni
base_parameters:
  - { name: ZZ1R, value: .nan, relative_std_dev_percent: .inf }
