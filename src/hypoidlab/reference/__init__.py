"""Independent analytical mesh-stiffness references for the spur verification.

* :mod:`.potential_energy` — potential-energy method with the fillet-foundation term of
  Sainsot et al. (2004) (independent pairs added; plus a diagnostic estimate with the disc twist
  shared by the loaded teeth);
* :mod:`.iso6336` — ISO 6336-1:2019 single stiffness c′ and mesh stiffness c_γα;
* :mod:`.kuang_yang` — the empirical tooth stiffness of Kuang & Yang (1992).

They share no code with the FE/LTCA chain they verify; they accept plain numbers
(:class:`~.potential_energy.ToothData`) or any SpurGear/SpurPair-like object.
"""
