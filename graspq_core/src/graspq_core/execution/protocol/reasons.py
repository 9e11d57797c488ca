"""Reason codes of a try: how each try of the lift protocol ended, and its score."""

#: Reason codes of a try: code -> (score, meaning).
REASONS = {
    'ok': ('SUCCESS', 'the object was still held after the 3 s hold'),
    'ik_failed': ('UNKNOWN', 'no arm configuration reaches the pre-grasp, grasp or lifted pose '
                             'within the IK tolerance (step 3)'),
    'table_collision': ('UNKNOWN', 'the arm or hand would intersect the table at the pre-grasp '
                                   'or grasp pose (step 3)'),
    'collision_on_approach': ('UNKNOWN', 'the hand touched the object at the pre-grasp pose, or '
                                         'pushed it away while moving to the grasp pose (step 4)'),
    'approach_failed': ('UNKNOWN', 'the arm ended farther than reach_tolerance from the grasp '
                                   'pose (step 4)'),
    'object_moved_before_close': ('UNKNOWN', 'the object moved on its own before the hand '
                                             'closed (unstable resting pose, step 4)'),
    'no_contact_on_close': ('FAIL', 'the closed hand does not touch the object (step 5)'),
    'slipped_on_lift': ('FAIL', 'the object was not lifted with the hand (step 6)'),
    'dropped_on_hold': ('FAIL', 'the object fell out of the hand during the hold (step 7)'),
    'dropped_on_disturbance': ('FAIL', 'the object was pushed out of the hand by the optional '
                                       'disturbance after the hold (protocol.disturbance)'),
    'predicted_to_fail': ('UNKNOWN', 'the post-closure model predicted the grasp below the '
                                     "goal's threshold: released instead of lifted (step 5)"),
    'cancelled': ('UNKNOWN', 'the try was cancelled before its score was known'),
    'no_pose_estimate': ('UNKNOWN', 'no object pose estimate arrived from the tracker (step 2)'),
    'robot_timeout': ('UNKNOWN', 'the robot stopped reporting (joint states or the tracked pose '
                                 'missing for longer than the timeout) or a motion did not '
                                 'arrive in time: the arm was stopped and the hand opened'),
    'operator_success': ('SUCCESS', "the operator's verdict: held, although the tracked pose said "
                                    'it was lost'),
    'operator_fail': ('FAIL', "the operator's verdict: not held, although the tracked pose said "
                              'it was'),
    'operator_not_valid': ('UNKNOWN', "the operator's verdict: the try does not count"),
    'motion_refused': ('UNKNOWN', 'a motion was refused: over the joint velocity limits, '
                                  'outside the workspace box, or rejected by the robot'),
    # the ros backend through control_msgs/action/FollowJointTrajectory: the controller's verdict
    'trajectory_rejected': ('UNKNOWN', 'the controller rejected the trajectory goal '
                                       '(FollowJointTrajectory): nothing moved'),
    'trajectory_aborted': ('UNKNOWN', 'the controller aborted the trajectory goal while it ran '
                                      '(FollowJointTrajectory, not for a tolerance)'),
    'trajectory_cancelled': ('UNKNOWN', 'someone else cancelled the trajectory goal on the '
                                        'controller (FollowJointTrajectory)'),
    'goal_tolerance_violated': ('UNKNOWN', 'the joints were not within the goal tolerance by '
                                           "the trajectory's end + goal_time_tolerance "
                                           '(FollowJointTrajectory GOAL_TOLERANCE_VIOLATED)'),
    'path_tolerance_violated': ('UNKNOWN', 'the joints left the path tolerance while the '
                                           'trajectory ran (FollowJointTrajectory '
                                           'PATH_TOLERANCE_VIOLATED)'),
}
