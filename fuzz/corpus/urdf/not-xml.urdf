robot name=r
