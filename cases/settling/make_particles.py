#!/usr/bin/env python3
"""Writes particles.csv for the settling scene: a loose polydisperse packing of
disks (and a few ellipses) on a jittered grid, to settle under gravity in a
box of 40 mm x 80 mm. Standard library only; the seed makes it reproducible."""
import random

random.seed(2026)
width, height = 0.04, 0.08
r_min, r_max = 0.0004, 0.0006
cell = 2.1 * r_max
nx, ny = int(width / cell), int(0.9 * height / cell)
with open("particles.csv", "w") as out:
    out.write("shape,x,y,theta,vx,vy,omega,r,a,b,material\n")
    for j in range(ny):
        for i in range(nx):
            x = (i + 0.5) * cell + random.uniform(-0.02, 0.02) * cell
            y = (j + 0.5) * cell + random.uniform(-0.02, 0.02) * cell
            r = random.uniform(r_min, r_max)
            out.write(f"disk,{x:.9g},{y:.9g},0,0,0,0,{r:.9g},,,0\n")
