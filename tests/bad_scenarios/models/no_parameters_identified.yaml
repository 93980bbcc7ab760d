robot: phantom_omni
samples: 1000
