---
creator: LAMMPS
timestep: 300
units: si
time: 0.0003
natoms: 3
boundary: [ p, p, p, p, f, f, ]
thermo:
  - keywords: [ Step, Temp, KinEng, c_rke, Press, PotEng, Pxx, ]
  - data: [ 300, 1516544041734109.5, 6.281451413513445e-08, 3.4766766922171697e-12, 0.02093817137837815, 0, 0.008886173726490174, ]
box:
  - [ 0, 0.01 ]
  - [ 0, 0.01 ]
  - [ 0, 0.02 ]
keywords: [ id, type, vx, vy, vz,  ]
data:
  - [ 1 , 1 , -0.0978809 , -0.083575 , -0.200787, ]
  - [ 2 , 2 , 0.05 , -0.03 , -0.002943, ]
  - [ 3 , 1 , -0.0521191 , 0.153575 , -0.105099, ]
...
