# io/ (URDF through urdfdom, scene files, reports, the command line) arrives with the URDF issue.
