<?xml version="1.0"?>
<!-- Windward's MAVLink dialect: common.xml plus what a sailing robot with a
     learning tack selector needs. See README.md beside this file. -->
<mavlink>
  <include>common.xml</include>
  <dialect>44</dialect>
  <enums>
    <enum name="WINDWARD_TACK_EVENT_KIND">
      <description>What happened in a tack manoeuvre.</description>
      <entry value="0" name="WINDWARD_TACK_EVENT_STARTED">
        <description>An attempt with a procedure started.</description>
      </entry>
      <entry value="1" name="WINDWARD_TACK_EVENT_SUCCEEDED">
        <description>The attempt reached the new tack; duration is its time.</description>
      </entry>
      <entry value="2" name="WINDWARD_TACK_EVENT_FAILED">
        <description>The attempt timed out; the next procedure follows.</description>
      </entry>
      <entry value="3" name="WINDWARD_TACK_EVENT_ABANDONED">
        <description>The attempt was interrupted by a new order (not recorded).</description>
      </entry>
      <entry value="4" name="WINDWARD_TACK_EVENT_COMPLETED">
        <description>The whole manoeuvre is over, the boat is on the new tack.</description>
      </entry>
      <entry value="5" name="WINDWARD_TACK_EVENT_IN_IRONS">
        <description>The attempt was given up before its timeout: stalled in irons or fallen back onto the old tack; the next procedure follows.</description>
      </entry>
    </enum>
    <enum name="WINDWARD_TACK_ORIGIN">
      <description>Who ordered a change of tack.</description>
      <entry value="0" name="WINDWARD_TACK_ORIGIN_UNKNOWN">
        <description>Not said (a sender without the origin field) or not known.</description>
      </entry>
      <entry value="1" name="WINDWARD_TACK_ORIGIN_NAVIGATION">
        <description>The navigation decided it (the mission's task).</description>
      </entry>
      <entry value="2" name="WINDWARD_TACK_ORIGIN_GROUND_STATION">
        <description>A ground station ordered it (MAV_CMD_WINDWARD_TACK_NOW), whichever one.</description>
      </entry>
    </enum>
    <enum name="WINDWARD_TACK">
      <description>A tack: which side the wind comes over.</description>
      <entry value="0" name="WINDWARD_TACK_UNKNOWN">
        <description>Not known (no wind reading).</description>
      </entry>
      <entry value="1" name="WINDWARD_TACK_PORT">
        <description>Wind over the port side.</description>
      </entry>
      <entry value="2" name="WINDWARD_TACK_STARBOARD">
        <description>Wind over the starboard side.</description>
      </entry>
    </enum>
    <enum name="WINDWARD_HELM_STATE">
      <description>The helm's state.</description>
      <entry value="0" name="WINDWARD_HELM_OFF">
        <description>The helm commands nothing (manual).</description>
      </entry>
      <entry value="1" name="WINDWARD_HELM_HOLDING">
        <description>Holding a heading.</description>
      </entry>
      <entry value="2" name="WINDWARD_HELM_MANOEUVRING">
        <description>Tacking or jibing with a procedure.</description>
      </entry>
      <entry value="3" name="WINDWARD_HELM_ON_TACK">
        <description>Sailing a tack at an angle to the wind.</description>
      </entry>
    </enum>
    <enum name="WINDWARD_TASK_KIND">
      <description>Kind of the mission task being run.</description>
      <entry value="0" name="WINDWARD_TASK_NONE">
        <description>No task (no mission, or not in Auto).</description>
      </entry>
      <entry value="1" name="WINDWARD_TASK_TO_WAYPOINT">
        <description>Sail to a waypoint.</description>
      </entry>
      <entry value="2" name="WINDWARD_TASK_KEEP_STATION">
        <description>Keep station near a marker.</description>
      </entry>
      <entry value="3" name="WINDWARD_TASK_OBSTACLE_WAYPOINTS">
        <description>Waypoint with an alternative when an obstacle is seen.</description>
      </entry>
      <entry value="4" name="WINDWARD_TASK_RETURN_TO_SAFETY_ZONE">
        <description>Return inside the safety zone.</description>
      </entry>
      <entry value="5" name="WINDWARD_TASK_START_TIMER">
        <description>Start a timer that jumps to a label.</description>
      </entry>
    </enum>
    <enum name="WINDWARD_CONTROL">
      <description>Who is in control of the boat.</description>
      <entry value="0" name="WINDWARD_CONTROL_AUTOPILOT">
        <description>The autopilot steers.</description>
      </entry>
      <entry value="1" name="WINDWARD_CONTROL_RC">
        <description>A human on the RC transmitter (the multiplexer selected the radio).</description>
      </entry>
      <entry value="2" name="WINDWARD_CONTROL_GCS">
        <description>A ground station took over (RC_CHANNELS_OVERRIDE in manual).</description>
      </entry>
    </enum>
    <enum name="WINDWARD_STRATEGY">
      <description>The tack selector's strategy (tack.strategy).</description>
      <entry value="0" name="WINDWARD_STRATEGY_UNKNOWN">
        <description>Not said (a sender without the field).</description>
      </entry>
      <entry value="1" name="WINDWARD_STRATEGY_AGING">
        <description>aging: recent times weigh more, old ones are forgotten.</description>
      </entry>
      <entry value="2" name="WINDWARD_STRATEGY_PAPER">
        <description>paper: the paper's Algorithm 1.</description>
      </entry>
      <entry value="3" name="WINDWARD_STRATEGY_ADAPTIVE">
        <description>adaptive: success probabilities and an adaptive timeout.</description>
      </entry>
      <entry value="4" name="WINDWARD_STRATEGY_FIXED">
        <description>fixed:NAME: always the one procedure.</description>
      </entry>
    </enum>
    <enum name="MAV_CMD">
      <description>Windward commands, sent with COMMAND_LONG or COMMAND_INT.</description>
      <entry value="44100" name="MAV_CMD_WINDWARD_TACK_NOW" hasLocation="false" isDestination="false">
        <description>Change tack now (Auto only): the helm starts a tack manoeuvre with its selector.</description>
        <param index="1">Empty</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44101" name="MAV_CMD_WINDWARD_RESET_SELECTOR" hasLocation="false" isDestination="false">
        <description>Forget the tack selector's statistics (every procedure untested again).</description>
        <param index="1">Empty</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44110" name="MAV_CMD_WINDWARD_MISSION" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): the mission's settings. A NAV_WAYPOINT whose acceptance radius (param2) is 0 takes this one.</description>
        <param index="1" label="Accept Radius" units="m">Default acceptance radius of the marks, in (0, 1000].</param>
        <param index="2" label="Zone Margin" units="m">Margin of the safety zone (the FENCE list's polygon), in [0, 1000]; NaN: the default, 5 m.</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44111" name="MAV_CMD_WINDWARD_TACK" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): the mission's overrides of the tack selector.</description>
        <param index="1" label="Timeout" units="s">Time allowed to one tack procedure, in [1, 600]. NaN: not given (the boat configuration's value).</param>
        <param index="2" label="Exploration">Exploration coefficient of the selector, in [0, 1]. NaN: not given (the boat configuration's value).</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44112" name="MAV_CMD_WINDWARD_PROCEDURES" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): the tack procedures the selector chooses among, in their initial order, numbered as the TACK_PROCn parameters (1 BasicTack, 2 TackSheetOut, 3 TackIncreaseAngleToWind, 4 BasicJibe, 5 InIronsRecovery, 6 SeaTack, 7 SeaJibe); 0 ends the list. A list longer than five goes on in the MAV_CMD_WINDWARD_PROCEDURES item that follows a full one.</description>
        <param index="1" label="First">1st procedure.</param>
        <param index="2" label="Second">2nd procedure, 0 none.</param>
        <param index="3" label="Third">3rd procedure, 0 none.</param>
        <param index="4" label="Fourth">4th procedure, 0 none.</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7" label="Fifth">5th procedure, 0 none.</param>
      </entry>
      <entry value="44113" name="MAV_CMD_WINDWARD_NAVIGATION" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): the mission's overrides of the navigation's angles and timing.</description>
        <param index="1" label="Beating Angle" units="deg">Close-hauled angle to the wind, in (20, 90). NaN: not given (the boat configuration's value).</param>
        <param index="2" label="Hysteresis" units="deg">Tack hysteresis, in [0, beating angle). NaN: not given (the boat configuration's value).</param>
        <param index="3" label="Min Interval" units="s">Least time between two decisions to tack, in [0, 600]. NaN: not given (the boat configuration's value).</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44114" name="MAV_CMD_WINDWARD_TACK_VOTE" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): the mission's overrides of the rolling vote near a mark.</description>
        <param index="1" label="Radius" units="m">Tack voting radius, in [0, 1000]. NaN: not given (the boat configuration's value).</param>
        <param index="2" label="Samples">Number of samples of the vote, a whole number in [1, 10000]. NaN: not given (the boat configuration's value).</param>
        <param index="3" label="Fraction">Fraction of the samples needed to tack, in (0.5, 1]. NaN: not given (the boat configuration's value).</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44115" name="MAV_CMD_WINDWARD_STATION" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): follows the NAV_LOITER_TIME of a keep-station task and gives its reaching angle (without it, 75 deg).</description>
        <param index="1" label="Wind Angle" units="deg">Angle off the wind of the reaches sailed inside the station, in [30, 150].</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44116" name="MAV_CMD_WINDWARD_START_TIMER" hasLocation="false" isDestination="false">
        <description>Mission item (MISSION list): a start-timer task: arms a timer and goes on at once; when it fires the mission jumps to the item param2 names.</description>
        <param index="1" label="Delay" units="s">Seconds before the jump, in (0, 604800].</param>
        <param index="2" label="Jump To">Sequence number of the item jumped to: the first item of a task.</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5">Empty</param>
        <param index="6">Empty</param>
        <param index="7">Empty</param>
      </entry>
      <entry value="44120" name="MAV_CMD_WINDWARD_OBSTACLE_ALTERNATIVE" hasLocation="true" isDestination="false">
        <description>Mission item (MISSION list): follows the NAV_WAYPOINT of an obstacle-waypoints task and gives its alternative mark: the boat sails to the waypoint, or to this mark once an obstacle is sighted on the way.</description>
        <param index="1" label="Detect Range" units="m">Sightings further than this do not count, in (0, 1000].</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5" label="Latitude">Latitude of the alternative mark.</param>
        <param index="6" label="Longitude">Longitude of the alternative mark.</param>
        <param index="7" label="Altitude" units="m">Ignored.</param>
      </entry>
      <entry value="44121" name="MAV_CMD_WINDWARD_SIM_OBSTACLE" hasLocation="true" isDestination="false">
        <description>Mission item (MISSION list): an obstacle the simulator places in the water (the boat does not keep out of it: it is seen and avoided by an obstacle-waypoints task, so it is not a fence).</description>
        <param index="1" label="Radius" units="m">Radius of the obstacle, in (0, 1000].</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5" label="Latitude">Latitude of its centre.</param>
        <param index="6" label="Longitude">Longitude of its centre.</param>
        <param index="7" label="Altitude" units="m">Ignored.</param>
      </entry>
      <entry value="44122" name="MAV_CMD_WINDWARD_SIM_START" hasLocation="true" isDestination="false">
        <description>Mission item (MISSION list): where the simulator starts the boat.</description>
        <param index="1" label="Heading" units="deg">Initial heading, in [0, 360).</param>
        <param index="2">Empty</param>
        <param index="3">Empty</param>
        <param index="4">Empty</param>
        <param index="5" label="Latitude">Latitude.</param>
        <param index="6" label="Longitude">Longitude.</param>
        <param index="7" label="Altitude" units="m">Ignored.</param>
      </entry>
    </enum>
  </enums>
  <messages>
    <message id="168" name="WIND">
      <description>Wind estimate. Same id, name and fields as ardupilotmega.xml's WIND, so tools that know
        ArduPilot's dialect decode it; defined here because common.xml lacks it.</description>
      <field type="float" name="direction" units="deg">Wind direction (that wind is coming from).</field>
      <field type="float" name="speed" units="m/s">Wind speed in ground plane.</field>
      <field type="float" name="speed_z" units="m/s">Vertical wind speed.</field>
    </message>
    <message id="44000" name="WINDWARD_PROCEDURE">
      <description>One tack procedure of the selector's list, one message per procedure, in the current order.</description>
      <field type="uint8_t" name="index">Position in the selector's current order (0 = tried first).</field>
      <field type="uint8_t" name="count">Number of procedures in the list.</field>
      <field type="char[24]" name="name">Procedure name, NUL padded.</field>
      <field type="float" name="weight">Sort weight (lowest first).</field>
      <field type="float" name="mean" units="s">Mean of the last times; NaN when none.</field>
      <field type="float[10]" name="last_times" units="s">Last attempt times, oldest first; only times_count are valid.</field>
      <field type="uint8_t" name="times_count">Number of valid entries in last_times.</field>
      <field type="uint16_t" name="attempts">Attempts recorded.</field>
      <field type="uint16_t" name="successes">Attempts that succeeded.</field>
      <field type="uint16_t" name="failures">Attempts that timed out.</field>
      <field type="uint8_t" name="initial_position">Position in the configured list (InitPos).</field>
      <field type="uint8_t" name="running">1 while this procedure is the one being attempted.</field>
      <extensions/>
      <field type="uint8_t" name="explored">1 when the selector drew this procedure to be explored in its current order (its weight is then the draw, not a time).</field>
    </message>
    <message id="44001" name="WINDWARD_TACK_EVENT">
      <description>A tack manoeuvre event.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="duration" units="s">Time since the attempt (or the manoeuvre for COMPLETED) started.</field>
      <field type="uint8_t" name="kind" enum="WINDWARD_TACK_EVENT_KIND">What happened.</field>
      <field type="uint8_t" name="procedure_index">Procedure's position in the configured list.</field>
      <field type="char[24]" name="procedure_name">Procedure name, NUL padded.</field>
      <field type="uint8_t" name="tack" enum="WINDWARD_TACK">The tack the manoeuvre goes to.</field>
      <field type="uint8_t" name="attempt">Attempt number within the manoeuvre, from 1.</field>
      <extensions/>
      <field type="uint8_t" name="origin" enum="WINDWARD_TACK_ORIGIN">Who ordered the change of tack this manoeuvre carries out.</field>
    </message>
    <message id="44002" name="WINDWARD_SAILING_STATE">
      <description>Sailing state: wind, helm, task, selector settings, who is in control.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="float" name="apparent_wind_angle" units="deg">Apparent wind angle, signed from the bow, positive over starboard.</field>
      <field type="float" name="apparent_wind_speed" units="m/s">Apparent wind speed.</field>
      <field type="float" name="true_wind_direction" units="deg">True wind direction, where it comes from, compass.</field>
      <field type="float" name="true_wind_speed" units="m/s">True wind speed.</field>
      <field type="float" name="rudder" units="deg">Rudder angle, positive turns the bow to starboard.</field>
      <field type="float" name="sheet">Sheet, 0 fully in, 1 fully out.</field>
      <field type="float" name="selector_timeout" units="s">Selector's attempt timeout.</field>
      <field type="float" name="selector_exploration">Selector's exploration coefficient.</field>
      <field type="uint16_t" name="task_index">Index of the current mission task.</field>
      <field type="uint8_t" name="helm_state" enum="WINDWARD_HELM_STATE">Helm state.</field>
      <field type="uint8_t" name="task_kind" enum="WINDWARD_TASK_KIND">Kind of the current task.</field>
      <field type="uint8_t" name="control" enum="WINDWARD_CONTROL">Who is in control.</field>
      <field type="uint8_t" name="tack" enum="WINDWARD_TACK">Current tack.</field>
      <extensions/>
      <field type="uint8_t" name="strategy" enum="WINDWARD_STRATEGY">The tack selector's strategy; selector_timeout is the timeout it has in force.</field>
    </message>
  </messages>
</mavlink>
