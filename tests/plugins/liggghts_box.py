"""The LIGGGHTS input head shared by the fix tests (imported as liggghts_box): one grain of
0.8 mm, 2600 kg/m3, in a 2 x 2 x 3 mm box, periodic x y, fixed z, SI units."""


def one_grain_box(y=0.001):
    """Input lines up to the grain's properties; y [m] is the grain's initial y."""
    return f"""
atom_style granular
atom_modify map array sort 0 0.0
boundary p p f
newton off
communicate single vel yes
units si
region box block 0 0.002 0 0.002 0 0.003 units box
create_box 1 box
neighbor 0.0001 bin
create_atoms 1 single 0.001 {y:g} 0.0015 units box
set atom 1 diameter 0.0008 density 2600
"""
