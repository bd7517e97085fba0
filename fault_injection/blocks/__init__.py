"""The design's campaign plugins, one module per block (and its helpers).

Each ``dut/<block>/block.yaml`` names its module here under ``plugins:
campaign:``; the module defines ``Plugin``, a subclass of
:class:`siftqual.fault_injection.plugin.CampaignPlugin` (the interface and
its defaults are described there and in fault_injection/README.md):

* match.py: the matching core (match_top), keypoint-stream workload,
  outcome from the output bytes and the status registers;
* frontend.py, frontend_judge.py: the front end (frontend_top, and its parts
  rx and bayer), GVSP workload, frame-level effects;
* dog.py, dog_results.py, dog_judge.py: the pyramid (dog_pyramid), grey-frame
  workload, layer- and keypoint-level effects.

These modules import the engine (fault_injection/*.py); the engine imports
none of them: it finds a block's plugin through its description.
"""
