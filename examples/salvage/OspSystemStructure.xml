<?xml version="1.0" encoding="utf-8"?>
<!-- The salvage system of SystemStructure.ssd (noise, sensor filter, LSTM predictor with a 3 s
     horizon, SAHC mode) for libcosim (cosim run / libcosimpy). Sources are relative to this
     file: copy or link the packaged FMUs (target/fmu/*.fmu) into examples/salvage/resources/,
     or load with SAHC_FMU_DIR=target/fmu in this project's master. Connections list the output
     first. libcosim's fixedStep algorithm is a Jacobi scheme; this project's master reads it so. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <EndTime>600.0</EndTime>
  <BaseStepSize>0.005</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="barge" source="resources/barge_motion.fmu"/>
    <!-- the measurement chain of sensor_noise.ssv, on the sensor and on the predictor's contract -->
    <Simulator name="sensor" source="resources/sensor_filter.fmu" stepSize="0.1">
      <InitialValues>
        <InitialValue variable="noise_heave"><Real value="0.063"/></InitialValue>
        <InitialValue variable="noise_pitch"><Real value="0.00239"/></InitialValue>
        <InitialValue variable="omega_n"><Real value="0.8"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="predictor" source="resources/predictor_lstm.fmu" stepSize="0.1">
      <InitialValues>
        <InitialValue variable="noise_heave"><Real value="0.063"/></InitialValue>
        <InitialValue variable="noise_pitch"><Real value="0.00239"/></InitialValue>
        <InitialValue variable="omega_n"><Real value="0.8"/></InitialValue>
        <InitialValue variable="horizon"><Real value="3.0"/></InitialValue>
        <InitialValue variable="sample_period"><Real value="0.1"/></InitialValue>
        <InitialValue variable="input_filter"><Integer value="1"/></InitialValue>
        <InitialValue variable="target"><Integer value="1"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_1" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="-40"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_2" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="-30"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_3" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="-20"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_4" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="-10"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_5" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="0"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_6" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="10"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_7" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="20"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_8" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="30"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="sahc_9" source="resources/sahc_cylinder.fmu">
      <InitialValues>
        <InitialValue variable="x_position"><Real value="40"/></InitialValue>
        <InitialValue variable="mode"><Integer value="2"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="slings" source="resources/sling_set.fmu"/>
    <Simulator name="wreck" source="resources/wreck_dynamics.fmu"/>
  </Simulators>
  <Connections>
    <VariableConnection>
      <Variable simulator="barge" name="heave"/>
      <Variable simulator="sensor" name="heave"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="barge" name="pitch"/>
      <Variable simulator="sensor" name="pitch"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sensor" name="heave_filtered"/>
      <Variable simulator="predictor" name="heave"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sensor" name="pitch_filtered"/>
      <Variable simulator="predictor" name="pitch"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_1" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_1" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_2" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_2" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_3" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_3" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_4" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_4" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_5" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_5" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_6" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_6" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_7" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_7" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_8" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_8" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="heave_pred"/>
      <Variable simulator="sahc_9" name="heave_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="predictor" name="pitch_pred"/>
      <Variable simulator="sahc_9" name="pitch_ref"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="barge" name="heave"/>
      <Variable simulator="slings" name="barge_heave"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="barge" name="pitch"/>
      <Variable simulator="slings" name="barge_pitch"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_1" name="x_c"/>
      <Variable simulator="slings" name="sling[1].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[1].tension"/>
      <Variable simulator="sahc_1" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_2" name="x_c"/>
      <Variable simulator="slings" name="sling[2].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[2].tension"/>
      <Variable simulator="sahc_2" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_3" name="x_c"/>
      <Variable simulator="slings" name="sling[3].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[3].tension"/>
      <Variable simulator="sahc_3" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_4" name="x_c"/>
      <Variable simulator="slings" name="sling[4].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[4].tension"/>
      <Variable simulator="sahc_4" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_5" name="x_c"/>
      <Variable simulator="slings" name="sling[5].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[5].tension"/>
      <Variable simulator="sahc_5" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_6" name="x_c"/>
      <Variable simulator="slings" name="sling[6].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[6].tension"/>
      <Variable simulator="sahc_6" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_7" name="x_c"/>
      <Variable simulator="slings" name="sling[7].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[7].tension"/>
      <Variable simulator="sahc_7" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_8" name="x_c"/>
      <Variable simulator="slings" name="sling[8].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[8].tension"/>
      <Variable simulator="sahc_8" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="sahc_9" name="x_c"/>
      <Variable simulator="slings" name="sling[9].x_c"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="sling[9].tension"/>
      <Variable simulator="sahc_9" name="tension"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="force"/>
      <Variable simulator="wreck" name="force"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="slings" name="moment"/>
      <Variable simulator="wreck" name="moment"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="wreck" name="heave"/>
      <Variable simulator="slings" name="wreck_heave"/>
    </VariableConnection>
    <VariableConnection>
      <Variable simulator="wreck" name="pitch"/>
      <Variable simulator="slings" name="wreck_pitch"/>
    </VariableConnection>
  </Connections>
</OspSystemStructure>
