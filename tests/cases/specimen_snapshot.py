"""A small specimen for the plot tests: a disk, an ellipse and a smaller disk
in a box 8 mm wide and 30 mm high (SNAPSHOT.csv and BOUNDARY.csv of
plot_specimen.py)."""

SNAPSHOT = (
    "id,shape,x,y,theta,r,a,b,material,contact_force\n"
    "0,disk,0.002,0.002,0,0.001,,,0,10\n"
    "1,ellipse,0.006,0.015,0.3,,0.0015,0.001,1,20\n"
    "2,disk,0.004,0.028,0,0.0009,,,0,5\n"
)
WALLS = (
    "wall,x0,y0,x1,y1\n0,0,0,0.008,0\n1,0.008,0.03,0,0.03\n"
    "2,0,0.03,0,0\n3,0.008,0,0.008,0.03\n"
)


def write_file(directory, name, text):
    """Writes `text` to directory/name; its path."""
    path = f"{directory}/{name}"
    with open(path, "w") as f:
        f.write(text)
    return path
