camera:
  theta1_deg: -3
