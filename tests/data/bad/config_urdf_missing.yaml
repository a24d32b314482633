# bad: the robot URDF named here does not exist
urdf: models/no_such_robot.urdf
