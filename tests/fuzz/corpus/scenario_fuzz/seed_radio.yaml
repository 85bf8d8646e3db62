network:
  loss: 0.05
  radio: {model: distance, range_m: 60, loss_at_range: 0.6, exponent: 2}
