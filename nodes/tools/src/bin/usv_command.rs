//! Steering commands and alert acknowledgements from the command line, as a
//! shore post sends them: publishes on `shore/command` (or `shore/alarm_ack`)
//! and waits until the vessel answers on `control/status` (or
//! `alarms/state`), then prints the answer. Exit status 0 = done, 1 =
//! refused (the controller's reason is printed), 2 = no answer in time.
//!
//!   usv-command track [--plan-id ID] [--revision N]
//!   usv-command heading [--deg D]        (no --deg: hold the present heading)
//!   usv-command rudder --deg D           (manual rudder, + starboard)
//!   usv-command stop
//!   usv-command ack ALERT_ID | silence ALERT_ID

use clap::{Parser, Subcommand};
use futures::StreamExt;
use std::time::{Duration, Instant};
use usv_msgs::topics;
use usv_msgs::usv::{AlarmAck, Alert, AlertList, ControlCommand, ControlStatus};

#[derive(Parser)]
#[command(about = "Send a steering command or an alert acknowledgement to the vessel and wait for its answer")]
struct Args {
    #[command(flatten)]
    common: usv_node::CommonArgs,
    /// Who commands (shown in control/status and on acknowledged alerts).
    #[arg(long, default_value = "usv-command")]
    post: String,
    /// Give up after this many seconds without the answer.
    #[arg(long, default_value_t = 15.0)]
    timeout: f64,
    #[command(subcommand)]
    what: What,
}

#[derive(Subcommand, Clone)]
enum What {
    /// Track control on the plan in force (optionally: only if it is this plan).
    Track {
        #[arg(long, default_value = "")]
        plan_id: String,
        #[arg(long, default_value_t = 0)]
        revision: u32,
    },
    /// Heading hold on a heading [degrees true], or the present one.
    Heading {
        #[arg(long, allow_negative_numbers = true)]
        deg: Option<f64>,
    },
    /// Manual rudder [degrees, + starboard].
    Rudder {
        #[arg(long, allow_negative_numbers = true)]
        deg: f64,
    },
    /// Stop steering: rudder amidships.
    Stop,
    /// Acknowledge an alert by id.
    Ack { alert_id: String },
    /// Silence an alert for 30 s.
    Silence { alert_id: String },
}

enum Answer {
    Done(String),
    Refused(String),
}

fn mode_name(m: u8) -> &'static str {
    match m {
        ControlStatus::MODE_STOP => "stop",
        ControlStatus::MODE_MANUAL => "manual rudder",
        ControlStatus::MODE_HEADING => "heading hold",
        ControlStatus::MODE_TRACK => "track",
        _ => "unknown",
    }
}

fn command_of(what: &What, post: &str) -> Option<ControlCommand> {
    let base = ControlCommand { post_id: post.to_owned(), heading_rad: f64::NAN, ..ControlCommand::default() };
    Some(match what {
        What::Track { plan_id, revision } => ControlCommand {
            mode: ControlCommand::MODE_TRACK,
            plan_id: plan_id.clone(),
            plan_revision: *revision,
            ..base
        },
        What::Heading { deg } => ControlCommand {
            mode: ControlCommand::MODE_HEADING,
            heading_rad: deg.map_or(f64::NAN, f64::to_radians),
            ..base
        },
        What::Rudder { deg } => {
            ControlCommand { mode: ControlCommand::MODE_MANUAL, rudder_rad: deg.to_radians(), ..base }
        }
        What::Stop => ControlCommand { mode: ControlCommand::MODE_STOP, ..base },
        What::Ack { .. } | What::Silence { .. } => return None,
    })
}

/// The controller's answer to `cmd` in a status, if this status is one.
fn judge_status(s: &ControlStatus, cmd: &ControlCommand, sent_at: Instant, now: Instant) -> Option<Answer> {
    if s.mode == cmd.mode && s.commanded_by == cmd.post_id && s.mode_reason.is_empty() {
        let place = if s.track_valid {
            format!(
                ", plan {} rev {}, XTE {:+.1} m, {:+.0} s on the plan",
                s.plan_id, s.plan_revision, s.xte_m, s.time_ahead_s
            )
        } else {
            String::new()
        };
        return Some(Answer::Done(format!("{}{place}", mode_name(s.mode))));
    }
    // A refusal names the requested mode; give the controller a moment so an
    // old refusal in the latched status is not taken for the answer.
    if s.mode_reason.starts_with(&format!("{} refused", mode_name(cmd.mode))) && now - sent_at > Duration::from_secs(2)
    {
        return Some(Answer::Refused(format!("{} (still in {})", s.mode_reason, mode_name(s.mode))));
    }
    None
}

fn judge_alerts(list: &AlertList, id: &str, silence: bool) -> Option<Answer> {
    let a = list.alerts.iter().find(|a| a.id == id)?;
    let done = if silence {
        a.state == Alert::STATE_ACTIVE_SILENCED
    } else {
        a.state == Alert::STATE_ACTIVE_ACKNOWLEDGED || a.state == Alert::STATE_NORMAL
    };
    done.then(|| Answer::Done(format!("{id}: {}", a.text)))
}

fn main() {
    let args = Args::parse();
    usv_node::logging::init("usv_command");
    let code = match run(&args) {
        Ok(Answer::Done(text)) => {
            println!("ok: {text}");
            0
        }
        Ok(Answer::Refused(text)) => {
            println!("refused: {text}");
            1
        }
        Err(text) => {
            eprintln!("usv-command: {text}");
            2
        }
    };
    std::process::exit(code);
}

fn run(args: &Args) -> Result<Answer, String> {
    let mut node = usv_node::NodeHandle::new(&format!("usv_command_{}", std::process::id()), &args.common)
        .map_err(|e| e.to_string())?;
    let command = command_of(&args.what, &args.post);
    let commands = node.publisher(&topics::SHORE_COMMAND).map_err(|e| e.to_string())?;
    let acks = node.publisher(&topics::SHORE_ALARM_ACK).map_err(|e| e.to_string())?;
    let statuses = node.subscription(&topics::CONTROL_STATUS).map_err(|e| e.to_string())?;
    let alerts = node.subscription(&topics::ALARMS_STATE).map_err(|e| e.to_string())?;
    let spinner = node.spinner().map_err(|e| e.to_string())?;
    let ex = smol::Executor::new();
    let spin_task = ex.spawn(spinner);
    let deadline = Instant::now() + Duration::from_secs_f64(args.timeout.max(0.5));
    let what = args.what.clone();
    let post = args.post.clone();
    smol::block_on(ex.run(async move {
        let mut answer = Err(format!("no answer from the vessel within {:.0} s", args.timeout));
        {
            let mut statuses = statuses.stream().fuse();
            let mut alerts = alerts.stream().fuse();
            let mut resend = StreamExt::fuse(smol::Timer::interval(Duration::from_secs(1)));
            let sent_at = Instant::now();
            let send = || match (&command, &what) {
                (Some(c), _) => commands.publish(c.clone()),
                (None, What::Ack { alert_id }) => acks.publish(AlarmAck {
                    alert_id: alert_id.clone(),
                    by: post.clone(),
                    action: AlarmAck::ACTION_ACKNOWLEDGE,
                    header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
                }),
                (None, What::Silence { alert_id }) => acks.publish(AlarmAck {
                    alert_id: alert_id.clone(),
                    by: post.clone(),
                    action: AlarmAck::ACTION_SILENCE,
                    header: usv_msgs::std_msgs::Header::new(usv_node::clock::now(), ""),
                }),
                (None, _) => {}
            };
            send();
            while Instant::now() < deadline {
                futures::select! {
                    s = statuses.next() => {
                        if let (Some(s), Some(c)) = (s, &command)
                            && let Some(a) = judge_status(&s, c, sent_at, Instant::now())
                        {
                            answer = Ok(a);
                            break;
                        }
                    }
                    l = alerts.next() => {
                        let found = match (&l, &what) {
                            (Some(l), What::Ack { alert_id }) => judge_alerts(l, alert_id, false),
                            (Some(l), What::Silence { alert_id }) => judge_alerts(l, alert_id, true),
                            _ => None,
                        };
                        if let Some(a) = found {
                            answer = Ok(a);
                            break;
                        }
                    }
                    // Commands are reliable, but a publisher that starts before
                    // discovery finds the vessel has nobody to deliver to.
                    _ = resend.next() => send(),
                }
            }
        }
        drop((commands, acks, statuses, alerts));
        usv_node::dds::leave(node, spin_task).await;
        answer
    }))
}
