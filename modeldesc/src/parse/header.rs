//! The root element: FMI version, model attributes, Co-Simulation capabilities, log
//! categories and default experiment; [`Cx::model_description`] assembles the whole
//! description from the other parts.

use super::attrs::Cx;
use super::tree::Elem;
use super::ParseError;
use crate::types::*;

impl Cx<'_> {
    pub(super) fn model_description(&self, root: &Elem) -> Result<ModelDescription, ParseError> {
        self.expect_root(root)?;
        let fmi_version = self.req(root, "fmiVersion")?.to_string();
        if !fmi_version.starts_with("2.") && fmi_version != "2" {
            return Err(self.err(
                root,
                format!("fmiVersion=\"{fmi_version}\", expected an FMI 2.0 description"),
            ));
        }
        let opt = |k: &str| root.attr(k).map(str::to_string);

        let cs_el = root.children_named("CoSimulation").next().ok_or_else(|| {
            self.err(root, "no <CoSimulation> element: expected a Co-Simulation FMU (Model Exchange only is not supported)")
        })?;
        let co_simulation = self.co_simulation(cs_el)?;
        let log_categories = self.log_categories(root)?;
        let default_experiment = self.default_experiment(root)?;
        let types = self.type_definitions(root)?;
        let mv = root
            .children_named("ModelVariables")
            .next()
            .ok_or_else(|| self.err(root, "no <ModelVariables> element"))?;
        let mut variables = Vec::new();
        for sv in &mv.children {
            if sv.name != "ScalarVariable" {
                continue;
            }
            variables.push(self.variable(sv, &types)?);
        }

        self.model_structure(root, &mut variables)?;

        Ok(ModelDescription {
            fmi_version,
            model_name: self.req(root, "modelName")?.to_string(),
            guid: self.req(root, "guid")?.to_string(),
            description: opt("description"),
            author: opt("author"),
            version: opt("version"),
            generation_tool: opt("generationTool"),
            generation_date_and_time: opt("generationDateAndTime"),
            variable_naming_convention: opt("variableNamingConvention"),
            co_simulation,
            log_categories,
            default_experiment,
            variables,
        })
    }

    /// The capabilities of `<CoSimulation>` (absent flags are false).
    fn co_simulation(&self, cs_el: &Elem) -> Result<CoSimulationCaps, ParseError> {
        let b = |k: &str| self.opt_bool(cs_el, k).map(|v| v.unwrap_or(false));
        Ok(CoSimulationCaps {
            model_identifier: self.req(cs_el, "modelIdentifier")?.to_string(),
            needs_execution_tool: b("needsExecutionTool")?,
            can_handle_variable_communication_step_size: b(
                "canHandleVariableCommunicationStepSize",
            )?,
            can_interpolate_inputs: b("canInterpolateInputs")?,
            max_output_derivative_order: self
                .opt_parse::<u32>(cs_el, "maxOutputDerivativeOrder")?
                .unwrap_or(0),
            can_run_asynchronuously: b("canRunAsynchronuously")?,
            can_be_instantiated_only_once_per_process: b("canBeInstantiatedOnlyOncePerProcess")?,
            can_not_use_memory_management_functions: b("canNotUseMemoryManagementFunctions")?,
            can_get_and_set_fmu_state: self
                .opt_bool_any(cs_el, &["canGetAndSetFMUstate", "canGetAndSetFMUState"])?
                .unwrap_or(false),
            can_serialize_fmu_state: self
                .opt_bool_any(cs_el, &["canSerializeFMUstate", "canSerializeFMUState"])?
                .unwrap_or(false),
            provides_directional_derivative: b("providesDirectionalDerivative")?,
        })
    }

    /// The `<Category>`s of `<LogCategories>`.
    fn log_categories(&self, root: &Elem) -> Result<Vec<LogCategory>, ParseError> {
        let mut log_categories = Vec::new();
        for lc in root.children_named("LogCategories") {
            for c in lc.children_named("Category") {
                log_categories.push(LogCategory {
                    name: self.req(c, "name")?.to_string(),
                    description: c.attr("description").map(str::to_string),
                });
            }
        }
        Ok(log_categories)
    }

    /// `<DefaultExperiment>`, if any.
    fn default_experiment(&self, root: &Elem) -> Result<Option<DefaultExperiment>, ParseError> {
        Ok(match root.children_named("DefaultExperiment").next() {
            None => None,
            Some(d) => Some(DefaultExperiment {
                start_time: self.opt_f64(d, "startTime")?,
                stop_time: self.opt_f64(d, "stopTime")?,
                tolerance: self.opt_f64(d, "tolerance")?,
                step_size: self.opt_f64(d, "stepSize")?,
            }),
        })
    }
}
