"""One class per rule or kind of duty; each says, for every candidate course and speed, what
its rule allows and what it prefers. The helm (``autopilot.helm.helm``) combines them."""
