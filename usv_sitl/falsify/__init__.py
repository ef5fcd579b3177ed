"""``usv-sitl falsify``: search the sampler's space for the encounters the judge grades worst,
with CMA-ES (``cma``) over a unit cube each of whose coordinates is one parameter of the
sampler (``space``), every candidate one ``usv-sitl batch`` run (``usv_sitl.campaign``), the
objective the smallest dimensionless margin of the run (``usv_sitl.campaign.margins``: a
judge check's margin over the scale of its threshold, or the closest pass over the safe
distance, less one); then the worst cases as scenario files, the failure regions, a picture."""
